// The ekonte extension: starts `ekonte lsp` (the `ekonte.path` setting
// names the executable) and lets it serve .ekonte files.
const vscode = require("vscode");
const { LanguageClient, TransportKind } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const command = vscode.workspace.getConfiguration("ekonte").get("path", "ekonte");
  const server = { command, args: ["lsp"], transport: TransportKind.stdio };
  client = new LanguageClient(
    "ekonte",
    "ekonte language server",
    { run: server, debug: server },
    { documentSelector: [{ scheme: "file", language: "ekonte" }, { scheme: "untitled", language: "ekonte" }] }
  );
  context.subscriptions.push(client);
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
