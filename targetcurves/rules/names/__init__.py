"""The names in a curve: its keys, its behaviours and its interpolation methods.

One rule per module, named after its code and name (`tc106_input_order.py`); the rules
package finds them (`targetcurves.rules.builtin_modules`)."""
