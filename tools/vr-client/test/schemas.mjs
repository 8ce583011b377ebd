// Loads the forcebot-vr/1 JSON Schemas with ajv and validates a message by its "type".
import Ajv2020 from 'ajv/dist/2020.js';
import { readFileSync, readdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

export const schemaDir = join(dirname(fileURLToPath(import.meta.url)), '../../../control/vr/schema');

export function loadSchemas() {
  const ajv = new Ajv2020({ strict: true, allErrors: true });
  const byType = {};
  for (const f of readdirSync(schemaDir).filter((n) => n.endsWith('.schema.json'))) {
    byType[f.replace('.schema.json', '')] = ajv.compile(JSON.parse(readFileSync(join(schemaDir, f), 'utf8')));
  }
  const validate = (msg) => {
    const v = msg && typeof msg.type === 'string' ? byType[msg.type] : undefined;
    if (!v) return { ok: false, why: `no schema for type ${msg && msg.type}` };
    const ok = v(msg);
    return { ok, why: ok ? '' : ajv.errorsText(v.errors) };
  };
  return { validate, names: Object.keys(byType) };
}
