// A student's agent with a bug from its fifth call on, for tests/e2e/agent_*.test.mjs.
let calls = 0;
export function act() {
  const table = ++calls >= 5 ? null : { best: 2 };
  return table.best; // line 5: a TypeError from the fifth call on
}
