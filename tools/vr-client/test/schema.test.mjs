// The forcebot-vr/1 JSON Schemas (control/vr/schema/) compile under ajv (draft 2020-12, strict) and classify the
// shared examples (control/vr/schema/examples.json) as the protocol says; the C++ decoder checks the same file.
// Run: node --test tools/vr-client/test/schema.test.mjs
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { loadSchemas, schemaDir } from './schemas.mjs';
import { readFileSync } from 'node:fs';

test('every schema compiles and every example is classified as documented', () => {
  const { validate, names } = loadSchemas();
  assert.deepEqual(names.sort(), ['contact', 'error', 'heartbeat', 'hello', 'ping', 'pong', 'state', 'stop', 'terrain']);
  const ex = JSON.parse(readFileSync(`${schemaDir}/examples.json`, 'utf8'));
  for (const e of ex.client) {
    const r = validate(e.message);
    assert.equal(r.ok, e.valid, `${JSON.stringify(e.message)}: ${r.why}`);
  }
});
