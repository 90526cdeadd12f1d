// Tokenises every file given with the extension's TextMate grammar (the
// engine VS Code uses: vscode-textmate on vscode-oniguruma) and fails on any
// text outside a token of the grammar's own (scopes beyond `source.ekonte`).
// Usage: node grammar.cjs NODE_MODULES FILE...
const fs = require("fs");
const path = require("path");
const modules = process.argv[2];
const files = process.argv.slice(3);
const tm = require(path.join(modules, "vscode-textmate"));
const onig = require(path.join(modules, "vscode-oniguruma"));

async function main() {
  const wasm = fs.readFileSync(path.join(modules, "vscode-oniguruma/release/onig.wasm"));
  await onig.loadWASM(wasm.buffer.slice(wasm.byteOffset, wasm.byteOffset + wasm.byteLength));
  const registry = new tm.Registry({
    onigLib: Promise.resolve({
      createOnigScanner: (p) => new onig.OnigScanner(p),
      createOnigString: (s) => new onig.OnigString(s),
    }),
    loadGrammar: async () => {
      const file = path.join(__dirname, "..", "syntaxes", "ekonte.tmLanguage.json");
      return tm.parseRawGrammar(fs.readFileSync(file, "utf8"), file);
    },
  });
  const grammar = await registry.loadGrammar("source.ekonte");
  let bad = 0;
  let tokens = 0;
  for (const file of files) {
    let stack = tm.INITIAL;
    const lines = fs.readFileSync(file, "utf8").split("\n");
    lines.forEach((line, i) => {
      const r = grammar.tokenizeLine(line, stack);
      for (const t of r.tokens) {
        const text = line.slice(t.startIndex, t.endIndex);
        tokens++;
        if (t.scopes.length < 2 && text.trim() !== "") {
          bad++;
          console.log(`${file}:${i + 1}:${t.startIndex + 1}: unmatched ${JSON.stringify(text)}`);
        }
      }
      stack = r.ruleStack;
    });
  }
  console.log(`${files.length} files, ${tokens} tokens, ${bad} unmatched`);
  process.exit(bad === 0 && files.length > 0 ? 0 : 1);
}

main().catch((e) => {
  console.error(e);
  process.exit(2);
});
