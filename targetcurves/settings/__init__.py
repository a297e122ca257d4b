"""The project's settings, shared by `lint` and `format` (and whatever command reads the
project's configuration next): `project` (configuration files, `extend`, the shared settings),
`files` (which files a folder holds, excludes, .gitignore), `globs` (the glob dialect), `format`
(the formatter's section). The linter's own settings are targetcurves/lint/config.py.
"""
