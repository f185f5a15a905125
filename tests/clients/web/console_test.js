// The web console in a real browser: headless Chromium (Debian's /usr/bin/chromium) driven by
// puppeteer-core, against a real sextantd running the paper's 12-hour mission on a simulated
// clock and a real sextant-web (harness.js starts them). The clock is advanced with the
// `sextant` CLI, never by the page. SEXTANT_WEB_SCREENSHOTS: a directory to save console-*.png
// in (docs/figures).
'use strict';

const assert = require('node:assert/strict');
const http = require('node:http');
const path = require('node:path');
const { OPERATOR, VIEWER, MISSION, log, request, startStack, launchBrowser, run } = require('./harness');

// The first `count` event ids of an SSE response (read with node's http, then closed).
function firstEventIds(base, urlPath, headers, count) {
  return new Promise((resolve, reject) => {
    const req = http.get(base + urlPath, { headers }, (res) => {
      let text = '';
      const ids = [];
      res.on('data', (d) => {
        text += d;
        let m;
        const re = /^id: (\d+)$/gm;
        ids.length = 0;
        while ((m = re.exec(text))) ids.push(parseInt(m[1], 10));
        if (ids.length >= count) { req.destroy(); resolve({ status: res.statusCode, type: res.headers['content-type'], ids: ids.slice(0, count) }); }
      });
    });
    req.on('error', (e) => { if (e.code !== 'ECONNRESET') reject(e); });
    setTimeout(() => reject(new Error('no events')), 10000);
  });
}

async function main() {
  const shots = process.env.SEXTANT_WEB_SCREENSHOTS || '';
  const stack = await startStack();
  const { base, advance, advanceTo, getPlan } = stack;

  // --- The bridge itself: errors as HTTP statuses, tokens forwarded, SSE ids and resume.
  let r = await request(base, '/api/missions');
  assert.equal(r.status, 401, 'no token: sextantd says UNAUTHENTICATED');
  assert.equal((await r.json()).error.code, 'UNAUTHENTICATED');
  r = await request(base, '/api/missions/nope', { token: VIEWER });
  assert.equal(r.status, 404);
  r = await request(base, `/api/missions/${MISSION}/goals`, { token: VIEWER, method: 'POST',
                                                              body: { literal: '(sampled vent1)' } });
  assert.equal(r.status, 403, 'a viewer may not add goals');
  assert.equal((await r.json()).error.code, 'PERMISSION_DENIED');
  r = await request(base, `/api/missions/${MISSION}/goals`, { token: OPERATOR, method: 'POST',
                                                              body: { literal: '(sampled nowhere)', dryRun: true } });
  assert.equal(r.status, 404, 'an unknown name in a goal literal');
  r = await request(base, `/api/missions/${MISSION}/goals`, { token: OPERATOR, method: 'POST', body: '{"literal": 5' });
  assert.equal(r.status, 400);
  const ev = await firstEventIds(base, `/api/missions/${MISSION}/events?from=1`, { Authorization: 'Bearer ' + VIEWER }, 2);
  assert.equal(ev.status, 200);
  assert.match(ev.type, /text\/event-stream/);
  assert.deepEqual(ev.ids, [1, 2]);
  const resumed = await firstEventIds(base, `/api/missions/${MISSION}/events?from=1`,
                                      { Authorization: 'Bearer ' + VIEWER, 'Last-Event-ID': '2' }, 1);
  assert.deepEqual(resumed.ids, [3], 'Last-Event-ID resumes after the last event seen');
  log('bridge: statuses, SSE ids and resume ok');

  // --- The browser.
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage();
    const pageErrors = [];
    page.on('pageerror', (e) => pageErrors.push(e.message));
    await page.goto(base + '/', { waitUntil: 'load' });
    // Without a token the page asks for one.
    await page.waitForFunction(() => !document.getElementById('banner').hidden &&
                                      /401/.test(document.getElementById('banner').textContent));
    await page.type('#token', OPERATOR);
    await page.click('#login-button');

    // The mission list shows the mission with its state and clock.
    await page.waitForSelector(`#missions tr[data-mission="${MISSION}"]`);
    const missionRow = await page.$eval(`#missions tr[data-mission="${MISSION}"]`, (tr) => tr.textContent);
    assert.match(missionRow, /EXECUTING/);
    assert.match(missionRow, /08:00/);

    // One timeline row per action step of the plan.
    await page.waitForSelector('#timeline-svg');
    let plan = await getPlan();
    const actions = (p) => p.steps.filter((s) => s.kind === 'ACTION').length;
    const rows = () => page.$$eval('#timeline-svg g.step', (g) => g.length);
    await page.waitForFunction((n) => document.querySelectorAll('#timeline-svg g.step').length === n, {}, actions(plan));
    assert.equal(await rows(), actions(plan));
    assert.ok(await page.$('#timeline-svg g.step.proactive'), 'a proactive (green) step');
    assert.ok(await page.$('#timeline-svg g.step.deferred'), 'a deferred (orange) step');
    assert.ok(await page.$('#timeline-svg g.goal'), 'goal rows');
    log('timeline:', actions(plan), 'action rows');

    // The now line moves when the clock is advanced (by the CLI, not by the page).
    const nowX = () => page.$eval('#timeline-svg line.now', (l) => parseFloat(l.getAttribute('x1')));
    const x0 = await nowX();
    await advanceTo('10:35');
    await page.waitForFunction((x) => {
      const l = document.querySelector('#timeline-svg line.now');
      return l && parseFloat(l.getAttribute('x1')) > x + 1 && /10:35/.test(document.getElementById('mission-summary').textContent);
    }, { timeout: 10000 }, x0);
    assert.ok(await page.$('#timeline-svg rect.executed'), 'the executed part of a started step');
    assert.ok((await page.$$('#events li')).length > 5, 'events listed');
    if (shots) await page.screenshot({ path: path.join(shots, 'console-1035.png') });
    log('now line moved', x0, '->', await nowX());

    // Clicking a step shows its bounds, policy explanation and causal path.
    const domClick = (selector) => page.$eval(selector, (e) => e.dispatchEvent(new MouseEvent('click', { bubbles: true })));
    await domClick('#timeline-svg g.step.deferred text');
    await page.waitForFunction(() => !document.getElementById('step-details').hidden);
    const details = await page.$eval('#step-details', (d) => d.textContent);
    assert.match(details, /start \d\d:\d\d/);
    assert.match(details, /policy: deferred/);
    assert.match(details, /causal path: /);
    // ... and highlights it, and its causal path, in the causal graph.
    const selected = await page.$eval('#timeline-svg g.selected-row', (g) => g.dataset.step);
    assert.equal(await page.$eval('#graph-svg g.node.selected', (g) => g.dataset.step), selected);
    assert.ok((await page.$$('#graph-svg g.edge.on-path')).length >= 1, 'the causal path in the graph');
    assert.equal((await page.$$('#graph-svg g.node')).length, plan.steps.length, 'one graph node per step');

    // The event filter.
    await page.select('#event-kind', 'planChanged');
    const visible = await page.$$eval('#events li:not(.hidden)', (l) => l.map((x) => x.textContent));
    assert.ok(visible.length >= 1 && visible.every((t) => /PLAN/.test(t)), visible.join('\n'));
    await page.select('#event-kind', 'noclock');

    // 11:30: "(sampled vent1)", proactive, from the page: a dry-run preview first.
    await advanceTo('11:30');
    await page.waitForFunction(() => /11:30/.test(document.getElementById('mission-summary').textContent));
    const before = await getPlan();
    const beforeRows = await rows();
    await page.type('#goal-literal', '(sampled vent1)');
    await page.select('#goal-policy', 'EARLIEST_START');
    await page.click('#goal-preview');
    await page.waitForFunction(() => !document.getElementById('preview-bar').hidden);
    await page.waitForSelector('#timeline-svg[data-preview="1"] g.preview-new');
    assert.match(await page.$eval('#preview-text', (e) => e.textContent), /would be ADMITTED/);
    assert.equal((await getPlan()).version, before.version, 'a dry run changes nothing');
    if (shots) await page.screenshot({ path: path.join(shots, 'console-1130-preview.png') });
    await page.click('#preview-commit');
    await page.waitForFunction((v, n) => {
      const svg = document.getElementById('timeline-svg');
      return svg && svg.dataset.preview === '0' && parseInt(svg.dataset.version, 10) > v &&
             svg.querySelectorAll('g.step').length > n;
    }, { timeout: 10000 }, parseInt(before.version, 10), beforeRows);
    plan = await getPlan();
    assert.ok(parseInt(plan.version, 10) > parseInt(before.version, 10));
    assert.equal(await rows(), actions(plan));
    const labels = await page.$$eval('#timeline-svg g.step text', (t) => t.map((x) => x.textContent));
    assert.ok(labels.some((l) => /sample auv1 vent1/.test(l)), labels.join('\n'));
    await page.waitForFunction(() => [...document.querySelectorAll('#goals tr.goal-row')]
        .some((tr) => /\(sampled vent1\)/.test(tr.textContent) && /ADMITTED/.test(tr.textContent)));
    assert.match(await page.$eval('#goal-message', (e) => e.textContent), /ADMITTED \(plan version \d+\)/);
    log('vent1 added: plan version', before.version, '->', plan.version, 'rows', beforeRows, '->', await rows());

    // A goal that cannot be met is refused, and the page shows the reason.
    await page.$eval('#goal-literal', (e) => { e.value = ''; });
    await page.type('#goal-literal', '(at auv1 surface)');
    await page.select('#goal-policy', 'EARLIEST_START');
    await page.type('#goal-latest', '11:45');
    await page.click('#goal-submit');
    await page.waitForFunction(() => /Refused|REFUSED/.test(document.getElementById('goal-message').textContent));
    const refusal = await page.$eval('#goal-message', (e) => e.textContent);
    assert.match(refusal, /409|REFUSED/);
    assert.ok(refusal.length > 30, refusal);
    log('refusal shown:', refusal);
    await page.$eval('#goal-latest', (e) => { e.value = ''; });

    // Later in the mission, a step selected: the third screenshot.
    await advanceTo('15:00');
    await page.waitForFunction(() => /15:00/.test(document.getElementById('mission-summary').textContent));
    await page.waitForFunction(() => [...document.querySelectorAll('#goals tr.goal-row')]
        .some((tr) => /\(sampled vent1\)/.test(tr.textContent) && /ACHIEVED/.test(tr.textContent)), { timeout: 10000 });
    await page.$$eval('#timeline-svg g.step.deferred text', (t) => {
      if (t.length) t[t.length - 1].dispatchEvent(new MouseEvent('click', { bubbles: true }));
    });
    if (shots) await page.screenshot({ path: path.join(shots, 'console-1500.png') });

    // Change a goal from the page (previewed, then committed): a deadline for the surfacing.
    const v14 = parseInt((await getPlan()).version, 10);
    await domClick('#goals tr.goal-row[data-goal="0"] button.goal-change');
    await page.waitForFunction(() => /Change goal 0/.test(document.getElementById('goal-form-title').textContent));
    await page.$eval('#goal-latest', (e) => { e.value = ''; });
    await page.type('#goal-latest', '19:30');
    await page.click('#goal-preview');
    await page.waitForFunction(() => !document.getElementById('preview-bar').hidden);
    await page.click('#preview-commit');
    await page.waitForFunction(() => [...document.querySelectorAll('#goals tr.goal-row')]
        .some((tr) => tr.dataset.goal === '0' && /08:00\.\.19:30/.test(tr.textContent)), { timeout: 10000 });
    assert.ok(parseInt((await getPlan()).version, 10) > v14, 'the change made a new plan version');
    assert.match(await page.$eval('#goal-form-title', (e) => e.textContent), /Add a goal/);
    log('goal 0 changed from the page');

    // Cancel a goal from the page: dropped, a new plan version.
    const v15 = parseInt((await getPlan()).version, 10);
    await domClick('#goals tr.goal-row[data-goal="0"] button.goal-cancel');
    await page.waitForSelector('#confirm-bar:not([hidden])');
    await page.click('#confirm-yes');
    await page.waitForFunction(() => /DROPPED/.test(document.querySelector('#goals tr.goal-row[data-goal="0"]').textContent));
    assert.ok(parseInt((await getPlan()).version, 10) > v15);
    await page.waitForFunction((v) => parseInt(document.getElementById('timeline-svg').dataset.version, 10) > v, {}, v15);
    log('goal 0 cancelled from the page');
    assert.deepEqual(pageErrors, [], 'no script errors');

    // A viewer: read-only; a write tried anyway is refused 403 and the form says so.
    const context = await browser.createBrowserContext();
    const viewer = await context.newPage();
    await viewer.goto(base + '/', { waitUntil: 'load' });
    await viewer.type('#token', VIEWER);
    await viewer.click('#login-button');
    await viewer.waitForSelector('#timeline-svg g.step');
    await viewer.waitForFunction(() => document.body.classList.contains('readonly') &&
                                       document.getElementById('goal-fieldset').disabled);
    assert.match(await viewer.$eval('#goal-message', (e) => e.textContent), /Read-only/);
    assert.equal(await viewer.$$eval('#goals button.goal-cancel', (b) => b.filter((x) => x.offsetParent).length), 0,
                 'no visible cancel buttons');
    // Force the form open and submit: sextantd refuses, 403.
    await viewer.$eval('#goal-fieldset', (f) => { f.disabled = false; });
    await viewer.type('#goal-literal', '(sampled vent1)');
    const [response] = await Promise.all([
      viewer.waitForResponse((res) => res.url().endsWith(`/api/missions/${MISSION}/goals`) && res.request().method() === 'POST'),
      viewer.click('#goal-submit'),
    ]);
    assert.equal(response.status(), 403);
    await viewer.waitForFunction(() => /403 PERMISSION_DENIED/.test(document.getElementById('goal-message').textContent));
    assert.ok(await viewer.$eval('#goal-fieldset', (f) => f.disabled), 'the form is closed again');
    log('viewer: read-only, write refused 403');
    await context.close();

    // sextantd restarts on the same port and journal: its streams end CANCELLED at the
    // shutdown, and the page resumes by itself (no reload) once the server is back.
    const newestEvent = () => page.$eval('#events', (l) => parseInt(l.firstChild ? l.firstChild.dataset.sequence : '0', 10));
    const lastBeforeRestart = await newestEvent();
    await stack.stopSextantd();
    await page.waitForFunction(() => document.getElementById('stream-status').textContent !== 'live',
                               { timeout: 20000 });
    await stack.restartSextantd();
    await page.waitForFunction(() => document.getElementById('stream-status').textContent === 'live',
                               { timeout: 30000 });
    advance('30m');
    // The clock's advance reaches the page through the resumed stream, numbered after the
    // events it had before the restart (the journal kept the mission and its sequence).
    await page.waitForFunction((b) => {
      const top = document.getElementById('events').firstChild;
      return top && parseInt(top.dataset.sequence, 10) > b;
    }, { timeout: 20000 }, lastBeforeRestart);
    assert.doesNotMatch(await page.$eval('#stream-status', (e) => e.textContent), /ended/);
    assert.deepEqual(pageErrors, [], 'no script errors');
    log('sextantd restarted: the page resumed its stream after event', lastBeforeRestart);
  } finally {
    await browser.close();
  }
  log('PASS;', stack.advances, 'clock advances');
}

run(main);
