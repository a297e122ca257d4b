"""The rules that check curves against what the project declares they mean (docs/schema.md):
the declaration comes with the curve's facts (`CurveFacts.declaration`, from the
configuration's `curves` tables); a curve without one is never reported.

One rule per module, named after its code and name (`tc118_declared_dimension.py`); the rules
package finds them (`targetcurves.rules.builtin_modules`). `where` names a declaration in their
findings."""
