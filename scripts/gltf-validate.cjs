// Validate .glb/.gltf files with the Khronos glTF validator (npm package gltf-validator, installed
// by scripts/setup into .cache/node). Prints one line per file; exits 1 when any file has an error
// or a warning (infos and hints are listed but allowed).
//   node scripts/gltf-validate.cjs FILE...
const path = require('path');
const fs = require('fs');
const modules = process.env.COART_NODE_MODULES ||
                path.join(__dirname, '..', '.cache', 'node', 'node_modules');
const validator = require(path.join(modules, 'gltf-validator'));

(async () => {
  let bad = 0;
  for (const file of process.argv.slice(2)) {
    const bytes = new Uint8Array(fs.readFileSync(file));
    const report = await validator.validateBytes(bytes, {
      uri: file,
      maxIssues: 100,
      externalResourceFunction: (uri) =>
          Promise.resolve(new Uint8Array(fs.readFileSync(path.join(path.dirname(file), uri)))),
    });
    const i = report.issues;
    console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ` +
                `${i.numHints} hints (gltf-validator ${report.validatorVersion})`);
    for (const m of i.messages) console.log(`  ${m.severity === 0 ? 'error' : m.severity === 1 ? 'warning' : 'note'}: ${m.code} ${m.pointer || ''}: ${m.message}`);
    if (i.numErrors > 0 || i.numWarnings > 0) bad++;
  }
  process.exit(bad ? 1 : 0);
})().catch((e) => {
  console.error('coart: gltf-validate: ' + e.message);
  process.exit(2);
});
