// The targetcurves extension: starts `targetcurves server` and connects VS Code to it.
// Plain JavaScript (no build step): vscode-languageclient does the protocol.
"use strict";

const vscode = require("vscode");
const childProcess = require("child_process");

let client = null;

/** The command that starts the server: the `path` setting, else `<interpreter> -m targetcurves
 * server`, else `targetcurves server` from PATH. */
function serverCommand(config) {
  const path = config.get("path") || [];
  if (path.length > 0) {
    return { command: path[0], args: path.slice(1) };
  }
  const interpreter = config.get("interpreter");
  if (interpreter) {
    return { command: interpreter, args: ["-m", "targetcurves", "server"] };
  }
  return { command: "targetcurves", args: ["server"] };
}

/** The settings the server reads (initializationOptions and didChangeConfiguration). */
function serverSettings(config) {
  return {
    config: config.get("config") || null,
    isolated: config.get("isolated"),
    select: config.get("select"),
    extendSelect: config.get("extendSelect"),
    ignore: config.get("ignore"),
    unsafeFixes: config.get("unsafeFixes"),
    debounce: config.get("debounce"),
  };
}

/** Does the command run at all? A clear message instead of a silent failure. */
function checkCommand(server) {
  const probe = childProcess.spawnSync(server.command, [...server.args, "--check"], {
    encoding: "utf8",
    timeout: 20000,
  });
  if (probe.error || probe.status !== 0) {
    const detail = probe.error ? probe.error.message : (probe.stderr || "").trim();
    return `targetcurves: cannot start \`${server.command} ${server.args.join(" ")}\` (${detail}). ` +
      "Install it with `pip install 'targetcurves[lsp]'`, or set `targetcurves.path` or " +
      "`targetcurves.interpreter` in the settings.";
  }
  return null;
}

async function start(context) {
  const config = vscode.workspace.getConfiguration("targetcurves");
  const server = serverCommand(config);
  const problem = checkCommand(server);
  if (problem) {
    const choice = await vscode.window.showErrorMessage(problem, "Open Settings");
    if (choice === "Open Settings") {
      vscode.commands.executeCommand("workbench.action.openSettings", "targetcurves");
    }
    return;
  }
  const serverOptions = { command: server.command, args: server.args, options: { env: process.env } };
  const clientOptions = {
    documentSelector: [{ language: "targetware" }],
    initializationOptions: serverSettings(config),
    synchronize: {
      fileEvents: vscode.workspace.createFileSystemWatcher(
        "**/{*.graphics,*.particles,*.curve,*.curves,pyproject.toml,targetcurves.toml}"
      ),
    },
  };
  // loaded here, not at the top: the unit test runs this file without VS Code
  const { LanguageClient } = require("vscode-languageclient/node");
  client = new LanguageClient("targetcurves", "targetcurves", serverOptions, clientOptions);
  await client.start();
}

async function activate(context) {
  context.subscriptions.push(
    vscode.commands.registerCommand("targetcurves.restart", async () => {
      if (client) {
        await client.stop();
        client = null;
      }
      await start(context);
    }),
    vscode.workspace.onDidChangeConfiguration((event) => {
      if (!event.affectsConfiguration("targetcurves") || !client) {
        return;
      }
      if (event.affectsConfiguration("targetcurves.path") || event.affectsConfiguration("targetcurves.interpreter")) {
        vscode.commands.executeCommand("targetcurves.restart");
      } else {
        client.sendNotification("workspace/didChangeConfiguration", {
          settings: serverSettings(vscode.workspace.getConfiguration("targetcurves")),
        });
      }
    })
  );
  await start(context);
}

async function deactivate() {
  if (client) {
    await client.stop();
  }
}

module.exports = { activate, deactivate, serverCommand, serverSettings };
