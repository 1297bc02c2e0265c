// Writes the public-domain Stanford bunny of npm's `bunny` package as an OFF mesh.
// Usage: node bunny_target.js NODE_MODULES_DIR OUT.off
const path = require('path');
const fs = require('fs');
const bunny = require(path.resolve(process.argv[2], 'bunny'));
const lines = ['OFF', `${bunny.positions.length} ${bunny.cells.length} 0`];
for (const p of bunny.positions) lines.push(p.join(' '));
for (const c of bunny.cells) lines.push(`3 ${c.join(' ')}`);
fs.writeFileSync(process.argv[3] + '.tmp', lines.join('\n') + '\n');
fs.renameSync(process.argv[3] + '.tmp', process.argv[3]);
