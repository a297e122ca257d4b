// The extension's own logic, with a stand-in for the `vscode` module (no editor needed):
// which command starts the server, and which settings it is given.
"use strict";

const assert = require("assert");
const Module = require("module");

const load = Module._load;
Module._load = function (request, parent, isMain) {
  if (request === "vscode") {
    return {};
  }
  return load.call(this, request, parent, isMain);
};
const { serverCommand, serverSettings } = require("../../extension.js");

function settings(values) {
  return { get: (key) => (key in values ? values[key] : undefined) };
}

assert.deepStrictEqual(serverCommand(settings({})), { command: "targetcurves", args: ["server"] });
assert.deepStrictEqual(serverCommand(settings({ interpreter: "/venv/bin/python" })), {
  command: "/venv/bin/python",
  args: ["-m", "targetcurves", "server"],
});
assert.deepStrictEqual(serverCommand(settings({ path: ["/opt/tc", "server", "--stdio"], interpreter: "/py" })), {
  command: "/opt/tc",
  args: ["server", "--stdio"],
});
assert.deepStrictEqual(
  serverSettings(settings({ config: "", isolated: true, select: ["TC1"], ignore: ["TC113"], unsafeFixes: false, debounce: 50 })),
  { config: null, isolated: true, select: ["TC1"], extendSelect: undefined, ignore: ["TC113"], unsafeFixes: false, debounce: 50 }
);

// every setting the extension reads is declared in package.json
const declared = Object.keys(require("../../package.json").contributes.configuration.properties);
for (const key of ["path", "interpreter", "config", "isolated", "select", "extendSelect", "ignore", "unsafeFixes", "debounce"]) {
  assert.ok(declared.includes(`targetcurves.${key}`), key);
}
console.log("extension.test.js: ok");
