"""TC001–TC004: problems the parser and the loader find; the rules pass their findings on.

One rule per module, named after its code and name (`tc106_input_order.py`); the rules
package finds them (`targetcurves.rules.builtin_modules`)."""
