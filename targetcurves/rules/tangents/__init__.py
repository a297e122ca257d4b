"""The Bezier handles of a curve: present where needed, of the right size, not regressive.

One rule per module, named after its code and name (`tc106_input_order.py`); the rules
package finds them (`targetcurves.rules.builtin_modules`)."""
