"""The float limits: curves whose values leave the floats where the commands show them.

One rule per module, named after its code and name (`tc117_value_overflow.py`); the rules
package finds them (`targetcurves.rules.builtin_modules`)."""
