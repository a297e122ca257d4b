"""What a layer of ours holds, named once: the format version, the customData key, the
attribute namespace, the variant set of `--animation both` (docs/usd.md#layout).
"""

from __future__ import annotations

from collections.abc import Callable

#: 2: times in seconds (timeCodesPerSecond), attributes in the `targetcurves:` namespace
FORMAT_VERSION = 2
DICT_KEY = "targetcurves"


#: the namespace of every curve attribute: no curve name can meet a schema's attribute
NAMESPACE = "targetcurves"
#: the variant set of `--animation both`
VARIANT_SET = "animation"


#: a curve's keys (targetcurves.curves.reader.parse_path)
Keys = tuple[int | str, ...]
#: report(attribute path, message): a warning naming the attribute
Report = Callable[[str, str], None]
#: (time, value, method, pre width, pre slope, post width, post slope), widths in time codes
KnotRow = tuple[float, float, str, float, float, float, float]
