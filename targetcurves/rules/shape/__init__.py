"""The shape of a curve: its keys, its point tables, their lengths, types and order.

One rule per module, named after its code and name (`tc106_input_order.py`); the rules
package finds them (`targetcurves.rules.builtin_modules`)."""
