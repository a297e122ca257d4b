"""The text and its syntax: the lexer, the Lark parser of grammar/targetware.lark, the syntax tree."""
