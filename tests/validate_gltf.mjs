// Validates glTF files with the Khronos glTF-Validator and prints one JSON
// report summary per file: {"file", "errors", "warnings", "infos", "hints",
// "messages"}. Usage: node tests/validate_gltf.mjs VALIDATOR_DIR FILE...
// VALIDATOR_DIR is the npm prefix the `gltf-validator` package was installed
// into (its node_modules is looked up there). Exit code 3 when the package
// cannot be loaded, so the caller can tell "absent" from "invalid".
import { createRequire } from 'node:module';
import { readFile } from 'node:fs/promises';
import path from 'node:path';

const [dir, ...files] = process.argv.slice(2);
let validator;
try {
  validator = createRequire(path.resolve(dir, 'package.json'))('gltf-validator');
} catch (e) {
  console.error(`gltf-validator not found under ${dir}: ${e.message}`);
  process.exit(3);
}

for (const file of files) {
  const bytes = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 100,
    externalResourceFunction: (uri) =>
      readFile(path.resolve(path.dirname(file), decodeURIComponent(uri))).then(
        (b) => new Uint8Array(b),
      ),
  });
  const issues = report.issues;
  console.log(JSON.stringify({
    file,
    errors: issues.numErrors,
    warnings: issues.numWarnings,
    infos: issues.numInfos,
    hints: issues.numHints,
    messages: issues.messages.map((m) => `${m.code} ${m.pointer ?? ''}: ${m.message}`),
  }));
}
