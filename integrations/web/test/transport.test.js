import { describe, expect, it } from 'vitest';
import { decodeFloat32 } from '../src/base64.js';
import { createLatestWins } from '../src/latest.js';

describe('decodeFloat32', () => {
  it('reads little-endian float32, exactly', () => {
    const values = [0, -0, 1, -2.5, 1 / 3, 3.4028234663852886e38, 1.401298464324817e-45, 65535];
    const buf = new ArrayBuffer(values.length * 4);
    const view = new DataView(buf);
    values.forEach((v, i) => view.setFloat32(4 * i, v, true));
    const b64 = Buffer.from(buf).toString('base64');
    const out = decodeFloat32(b64);
    expect(Array.from(out)).toEqual(values.map((v) => Math.fround(v)));
    expect(Object.is(out[1], -0)).toBe(true);
  });

  it('rejects a byte count that is not a multiple of 4', () => {
    expect(() => decodeFloat32(Buffer.from([1, 2, 3]).toString('base64'))).toThrow(/3 bytes/);
  });
});

describe('createLatestWins', () => {
  it('keeps one request in flight and sends only the newest edit made meanwhile', async () => {
    const sent = [], results = [];
    const resolvers = [];
    const q = createLatestWins((v) => {
      sent.push(v);
      return new Promise((r) => resolvers.push(() => r(`packed ${v}`)));
    }, { onResult: (r) => results.push(r) });
    q.submit('a');
    q.submit('b');
    q.submit('c');
    expect(sent).toEqual(['a']);
    expect(q.busy()).toBe(true);
    resolvers.shift()();
    await new Promise((r) => setTimeout(r, 0));
    expect(sent).toEqual(['a', 'c']);      // 'b' was superseded before it was sent
    resolvers.shift()();
    await q.idle();
    expect(results).toEqual(['packed a', 'packed c']);
    expect(q.busy()).toBe(false);
  });

  it('reports errors and carries on', async () => {
    const errors = [], results = [];
    const q = createLatestWins(async (v) => {
      if (v === 'bad') throw new Error('rejected');
      return v;
    }, { onResult: (r) => results.push(r), onError: (e) => errors.push(e.message) });
    q.submit('bad');
    await q.idle();
    q.submit('good');
    await q.idle();
    expect(errors).toEqual(['rejected']);
    expect(results).toEqual(['good']);
  });
});
