"""Ship grammar/ and converters/ inside the package, in real wheels only.

The repository keeps them at the top (the project's fixed layout); the wheel puts them at
targetcurves/grammar and targetcurves/converters, so nothing generic lands at the top of
site-packages. An editable install serves the checkout instead (targetcurves/__init__.py finds
both there): copying them into site-packages would shadow the editable package.
"""

from hatchling.builders.hooks.plugin.interface import BuildHookInterface


class PackageDataHook(BuildHookInterface):
    PLUGIN_NAME = "custom"

    def initialize(self, version: str, build_data: dict) -> None:
        if self.target_name == "wheel" and version == "standard":
            build_data["force_include"]["grammar"] = "targetcurves/grammar"
            build_data["force_include"]["converters"] = "targetcurves/converters"
