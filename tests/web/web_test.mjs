// web_test.mjs — drives the web page in headless chromium against a real
// railvibd (started by tests/web/run.sh; RAILVIB_URL names it). Every check
// compares what the page shows with what the API itself answers for the
// same job, so nothing here hard-codes a computed number.
import fs from 'node:fs';
import path from 'node:path';
import {chromium} from 'playwright-core';

const BASE = process.env.RAILVIB_URL;
const SHOTS = process.env.SCREENSHOTS || 'build/screenshots';
const STEP_TIMEOUT = 120000; /* one job here takes seconds (tens on a loaded machine); two minutes mean something hangs */

let passed = 0, failed = 0;
function ok(name) { passed++; console.log(`ok   ${name}`); }
function bad(name, why) { failed++; console.log(`FAIL ${name}: ${why}`); }
function expect(name, cond, why) { if (cond) ok(name); else bad(name, why); return !!cond; }

async function api(p, init) {
    const r = await fetch(BASE + p, init);
    return {status: r.status, body: await r.json()};
}

/* runs one named check; an exception fails it (and the message says where) */
async function check(name, fn) {
    try {
        await fn(name);
    } catch (e) {
        bad(name, (e && e.message || String(e)).split('\n')[0]);
    }
}

const presets = (await api('/v1/presets')).body;
const exampleNames = Object.keys(presets.examples);

const browser = await chromium.launch({executablePath: process.env.CHROMIUM, headless: true,
                                       args: ['--no-sandbox', '--disable-gpu']});
const context = await browser.newContext({viewport: {width: 1440, height: 900}, acceptDownloads: true});
const page = await context.newPage();
page.setDefaultTimeout(STEP_TIMEOUT);
const pageErrors = [];
page.on('pageerror', e => pageErrors.push(e.message));
page.on('console', m => { if (m.type() === 'error') pageErrors.push(m.text()); });

const shot = name => page.screenshot({path: path.join(SHOTS, name + '.png'), fullPage: false});
const field = p => page.locator(`#composer [data-path="${p}"]`);
async function startFrom(name) {
    await page.click('#tab-compose');
    await page.selectOption('#start-from', name);
}

/* the job id of the last submission, from the watched-job panel */
async function submitAndWait() {
    await page.click('#submit');
    await page.waitForFunction(() => /^Job \S+/.test(document.getElementById('current-id').textContent));
    const id = (await page.textContent('#current-id')).split(' ')[1];
    await page.waitForFunction(() => ['successful', 'failed', 'dismissed'].includes(
        document.getElementById('current-progress').dataset.status));
    return id;
}

async function download(locator) {
    const [d] = await Promise.all([page.waitForEvent('download'), locator.click()]);
    return {name: d.suggestedFilename(), text: fs.readFileSync(await d.path(), 'utf8')};
}

await page.goto(BASE + '/');

await check('page/loads_with_presets', async name => {
    await page.waitForFunction(() => document.querySelectorAll('#start-from option').length > 1);
    /* every example of the service, and the page's own pass-by start while the service has none */
    const offered = await page.locator('#start-from option').evaluateAll(os => os.map(o => o.value));
    const missing = exampleNames.filter(n => !offered.includes(n));
    const own = offered.filter(n => !exampleNames.includes(n));
    const hasPassby = Object.values(presets.examples).some(d => d.kind === 'passby');
    expect(name, !missing.length && JSON.stringify(own) === JSON.stringify(hasPassby ? [] : ['new passby']),
           `not offered: ${missing}; offered beyond the service's: ${own}`);
    await page.waitForFunction(() => document.getElementById('health').textContent === 'service ok');
});

await check('page/api_key_in_session_storage', async name => {
    await page.fill('#api-key', 'k-test');
    await page.press('#api-key', 'Tab');
    const kept = await page.evaluate(() => sessionStorage.getItem('railvib.apiKey'));
    await page.fill('#api-key', '');
    await page.press('#api-key', 'Tab');
    const cleared = await page.evaluate(() => sessionStorage.getItem('railvib.apiKey'));
    expect(name, kept === 'k-test' && cleared === null, `stored ${kept}, after clearing ${cleared}`);
});

/* ---- a validation error from the server, next to its field ---- */
await check('compose/validation_error_next_to_field', async name => {
    await startFrom('dispersion_softer_table_1_7');
    const nu = field('/ground/layers/0/poisson_ratio');
    await nu.fill('0.5');
    const text = JSON.parse(await page.inputValue('#json-doc'));
    if (text.ground.layers[0].poisson_ratio !== 0.5) throw new Error('the JSON did not follow the form');
    await page.click('#submit');
    const msg = page.locator('#composer [data-path="/ground/layers/0/poisson_ratio"] + .field-error');
    await msg.waitFor();
    /* the server's own words for the same document */
    const direct = await api('/v1/jobs', {method: 'POST', body: JSON.stringify(text)});
    const rule = direct.body.errors && direct.body.errors[0].rule;
    const shown = await msg.textContent();
    const invalid = await nu.getAttribute('aria-invalid');
    await shot('compose-validation-error');
    expect(name, direct.status === 422 && shown.includes(rule) && invalid === 'true',
           `server ${direct.status} "${rule}", page shows "${shown}", aria-invalid ${invalid}`);
});

await check('compose/json_download', async name => {
    const f = await download(page.locator('#json-download'));
    const doc = JSON.parse(f.text);
    expect(name, f.name === 'dispersion.json' && doc.ground.layers[0].poisson_ratio === 0.5,
           `${f.name}: ${f.text.slice(0, 80)}`);
});

await check('compose/malformed_json_reported_at_editor', async name => {
    const before = await page.inputValue('#json-doc');
    await page.fill('#json-doc', before.replace(/}\s*$/, ''));
    await page.click('#submit');
    await page.waitForFunction(() => /Refused/.test(document.getElementById('submit-status').textContent));
    const st = await page.textContent('#json-status');
    expect(name, /JSON/i.test(st), `status near the editor: "${st}"`);
    await page.fill('#json-doc', before);
    await page.waitForTimeout(500); /* the editor's debounce */
});

/* ---- a dispersion job from its preset: curves and cut-on markers ---- */
let dispersionId = null;
await check('results/dispersion_curves_and_cut_ons', async name => {
    await startFrom('dispersion_softer_table_1_7');
    dispersionId = await submitAndWait();
    await page.locator('#results-plots .plot-card[data-plot="psv"] figure > svg').waitFor();
    const result = (await api(`/v1/jobs/${dispersionId}/results`)).body;
    const vlines = await page.locator('#results-plots .plot-card[data-plot="psv"] .vline').count();
    const modes = await page.locator('#results-plots .plot-card[data-plot="psv"] .legend li').count();
    await shot('results-dispersion');
    expect(name, vlines === result.psv.cut_on_frequencies.length && modes === result.psv.curves.length,
           `${vlines} cut-on lines and ${modes} modes drawn; the result has ${result.psv.cut_on_frequencies.length} and ${result.psv.curves.length}`);
});

/* the same ground entered as wave speeds: the layer's entry switched in the form (the page
   converts E, nu to cs, cp), and the service must find the same wave speeds */
await check('compose/wave_speed_entry_same_ground', async name => {
    const first = (await api(`/v1/jobs/${dispersionId}/results`)).body.wave_speeds;
    await startFrom('dispersion_softer_table_1_7');
    await page.selectOption('#composer tr[data-path="/ground/layers/0"] select', 'speeds');
    const doc = JSON.parse(await page.inputValue('#json-doc'));
    const layer = doc.ground.layers[0];
    if (!('shear_wave_speed' in layer) || 'youngs_modulus' in layer) throw new Error(`layer after the switch: ${JSON.stringify(layer)}`);
    const id = await submitAndWait();
    const again = (await api(`/v1/jobs/${id}/results`)).body.wave_speeds;
    const rel = (a, b) => Math.abs(a - b) / Math.abs(b);
    const worst = Math.max(rel(again.layers[0].shear, first.layers[0].shear),
                           rel(again.layers[0].compression, first.layers[0].compression),
                           rel(again.layers[0].rayleigh, first.layers[0].rayleigh));
    /* 1e-5: the page rounds the converted speeds to 6 significant digits */
    expect(name, worst < 1e-5, `largest relative difference of the layer's wave speeds ${worst}`);
});

await check('page/tabs_by_keyboard', async name => {
    await page.focus('#tab-results');
    await page.keyboard.press('ArrowRight');
    const sel = await page.getAttribute('#tab-compare', 'aria-selected');
    const focused = await page.evaluate(() => document.activeElement.id);
    const shown = await page.isVisible('#view-compare');
    await page.keyboard.press('ArrowLeft');
    expect(name, sel === 'true' && focused === 'tab-compare' && shown, `aria-selected ${sel}, focus ${focused}, view shown ${shown}`);
});

await check('results/load_speed_lines', async name => {
    await page.fill('#results-controls-speeds', '60, 120');
    await page.press('#results-controls-speeds', 'Tab'); /* leaving the field commits it */
    const n = await page.locator('#results-plots .plot-card[data-plot="psv"] .legend li').count();
    const result = (await api(`/v1/jobs/${dispersionId}/results`)).body;
    expect(name, n === result.psv.curves.length + 2, `${n} lines in the legend, expected modes + 2`);
});

await check('results/keyboard_readout', async name => {
    const svg = page.locator('#results-plots .plot-card[data-plot="psv"] figure > svg');
    await svg.focus();
    await page.keyboard.press('ArrowRight');
    await page.keyboard.press('ArrowRight');
    const t = await page.locator('#results-plots .plot-card[data-plot="psv"] .readout').textContent();
    expect(name, /mode 1: Frequency [0-9.]+ Hz, [0-9.e-]+ rad\/m/.test(t), `read-out "${t}"`);
});

/* ---- a job with progress: frequencies from the form's range filler ---- */
let pointIds = [];
await check('run/progress_bar_moves_and_plot_appears', async name => {
    await startFrom('ground_point_response_fig_3_18');
    await page.getByLabel('frequencies: first value').fill('2');
    await page.getByLabel('frequencies: last value').fill('80');
    await page.getByLabel('frequencies: number of values').fill('40');
    await page.getByRole('button', {name: 'Fill'}).click();
    const doc = JSON.parse(await page.inputValue('#json-doc'));
    if (doc.frequencies.length !== 40 || doc.frequencies[0] !== 2 || doc.frequencies[39] !== 80)
        throw new Error(`the range filler gave ${doc.frequencies.length} values from ${doc.frequencies[0]} to ${doc.frequencies.at(-1)}`);
    await page.evaluate(() => {
        window.__seen = [];
        const p = document.getElementById('current-progress');
        window.__rec = setInterval(() => window.__seen.push({v: p.value, s: p.dataset.status,
                                                          t: document.getElementById('current-stage').textContent}), 30);
    });
    await page.click('#submit');
    /* the screenshot while the bar is part-way (or, on a fast machine, once it is done) */
    await page.waitForFunction(() => {
        const p = document.getElementById('current-progress');
        return (p.dataset.status === 'running' && p.value > 0.05 && p.value < 1) || p.dataset.status === 'successful';
    });
    await shot('run-progress');
    const id = await submitAndWaitAlreadySubmitted();
    pointIds.push(id);
    const seen = await page.evaluate(() => { clearInterval(window.__rec); return window.__seen; });
    const mid = seen.filter(x => x.s === 'running' && x.v > 0 && x.v < 1);
    const values = new Set(mid.map(x => x.v));
    await page.locator('#results-plots .plot-card[data-plot="response"] figure > svg').waitFor();
    const result = (await api(`/v1/jobs/${id}/results`)).body;
    await shot('results-point-response');
    expect(name + '/moved', values.size >= 2 && mid.some(x => /\d+ % — \S/.test(x.t)),
           `progress while running: ${[...values].map(v => v.toFixed(2)).join(', ') || 'none'}; stages ${[...new Set(mid.map(x => x.t))].slice(0, 3).join(' | ')}`);
    /* the plot's CSV: one row per frequency of the result */
    const csv = await download(page.locator('#results-plots .plot-card[data-plot="response"] button', {hasText: 'CSV'}));
    const rows = csv.text.trim().split('\n');
    const values0 = rows.slice(1).map(r => Number(r.split(',')[1]));
    const w0 = Math.hypot(...result.w[0]);
    expect(name + '/csv', csv.name.endsWith('.csv') && rows.length === result.frequencies.length + 1 &&
           Math.abs(values0[0] - w0) <= 1e-12 * w0,
           `${csv.name}: ${rows.length} rows for ${result.frequencies.length} frequencies; |w(f0)| ${values0[0]} vs ${w0}`);
});

async function submitAndWaitAlreadySubmitted() {
    await page.waitForFunction(() => ['successful', 'failed', 'dismissed'].includes(
        document.getElementById('current-progress').dataset.status));
    return (await page.textContent('#current-id')).split(' ')[1];
}

await check('results/svg_and_png_download', async name => {
    const card = page.locator('#results-plots .plot-card[data-plot="response"]');
    const svg = await download(card.locator('button', {hasText: 'SVG'}));
    const [d] = await Promise.all([page.waitForEvent('download'), card.locator('button', {hasText: 'PNG'}).click()]);
    const png = fs.readFileSync(await d.path());
    expect(name, svg.text.includes('<svg') && svg.text.includes('Frequency (Hz)') &&
           png.subarray(1, 4).toString() === 'PNG' && png.length > 5000,
           `svg ${svg.text.length} chars, png ${png.length} bytes`);
});

/* ---- a second job on another ground, then compare the two ---- */
await check('compare/two_jobs_legend_from_differences', async name => {
    await page.click('#tab-compose');
    await page.selectOption('#composer select[aria-label="ground preset"]', 'softer_table_1_7');
    const id = await submitAndWait();
    pointIds.push(id);
    await page.click('#tab-jobs');
    for (const j of pointIds) await page.locator(`#jobs-table tr[data-job="${j}"] input[type=checkbox]`).check();
    await shot('jobs');
    await page.click('#jobs-compare');
    const legend = page.locator('#compare-plots .legend li');
    await legend.first().waitFor();
    const labels = await legend.allTextContents();
    await shot('compare');
    /* the two documents differ in the ground only: the legend must say so, and differently */
    expect(name, labels.length === 2 && labels.every(l => /ground|layer|base/.test(l)) && labels[0] !== labels[1],
           `legend: ${JSON.stringify(labels)}`);
});

await check('jobs/list_shows_statuses', async name => {
    await page.click('#tab-jobs');
    const list = (await api('/v1/jobs?limit=100')).body;
    await page.waitForFunction(n => document.querySelectorAll('#jobs-table tbody tr[data-job]').length === n, list.jobs.length);
    const statuses = await page.locator('#jobs-table tbody tr[data-job]').evaluateAll(rows => rows.map(r => r.dataset.status));
    const want = list.jobs.map(j => j.status);
    expect(name, JSON.stringify(statuses) === JSON.stringify(want), `page ${statuses}, service ${want}`);
});

/* ---- cancel a running job ---- */
await check('run/cancel', async name => {
    await page.click('#tab-compose');
    await startFrom('ground_point_response_fig_3_18');
    await page.getByLabel('frequencies: first value').fill('0.5');
    await page.getByLabel('frequencies: last value').fill('120');
    await page.getByLabel('frequencies: number of values').fill('2000');
    await page.getByRole('button', {name: 'Fill'}).click();
    await page.click('#submit');
    await page.waitForFunction(() => document.getElementById('current-progress').dataset.status === 'running');
    await page.click('#current-cancel');
    await page.waitForFunction(() => document.getElementById('current-progress').dataset.status === 'dismissed');
    const id = (await page.textContent('#current-id')).split(' ')[1];
    const st = (await api(`/v1/jobs/${id}`)).body;
    expect(name, st.status === 'dismissed', `the service says ${st.status}`);
});

/* a pasted roughness table with a word in it: the error names an element of the table,
   and the page shows it at the table it was pasted into */
await check('passby/pasted_roughness_error_at_its_table', async name => {
    const passbyStart = Object.entries(presets.examples).find(([, d]) => d.kind === 'passby');
    await startFrom(passbyStart ? passbyStart[0] : 'new passby');
    await page.selectOption('#composer select[aria-label="roughness 1 form"]', 'third_octave_levels');
    const ta = page.locator('#composer textarea[data-path="/roughness/third_octave_levels"]');
    await ta.fill('# wavelength (m)  level (dB re 1 um)\n0.5 10\n0.25 abc\n');
    await page.click('#submit');
    const msg = page.locator('#composer textarea[data-path="/roughness/third_octave_levels"] + .field-error');
    await msg.waitFor();
    const text = await msg.textContent();
    expect(name, /level\/1/.test(text) && /number/.test(text), `message at the table: "${text}"`);
});

/* ---- a small pass-by: an axle list (quasi-static only: seconds, where a
   train of vehicles with roughness takes minutes on a fresh table cache) ---- */
await check('passby/bands_units_limit_csv', async name => {
    const passbyStart = Object.entries(presets.examples).find(([, d]) => d.kind === 'passby');
    await startFrom(passbyStart ? passbyStart[0] : 'new passby');
    /* the page's own start, or the example with its site: a layered ground with receivers,
       and an axle list instead of vehicles */
    await page.selectOption('#composer select[aria-label="foundation"]', 'layered');
    if (!(await page.locator('#composer [data-path="/receivers"]').count()))
        await page.getByRole('button', {name: 'Add receivers'}).click();
    await page.selectOption('#composer select[aria-label="train from"]', 'axles');
    await field('/frequency_range/0').fill('4');
    await field('/frequency_range/1').fill('40');
    await field('/speed').fill('30');
    const kmh = await page.inputValue('#composer input[aria-label="Speed (km/h)"]');
    if (kmh !== '108') throw new Error(`30 m/s shown as ${kmh} km/h`);
    const sent = JSON.parse(await page.inputValue('#json-doc'));
    if ('roughness' in sent || !Array.isArray(sent.train.axles)) throw new Error('an axle train kept its roughness or lost its axles');
    const id = await submitAndWait();
    const st = (await api(`/v1/jobs/${id}`)).body;
    if (st.status !== 'successful') throw new Error(`the job ended ${st.status}: ${JSON.stringify(st.error)}`);
    const card = page.locator('#results-plots .plot-card[data-plot="levels"]');
    await card.locator('figure > svg').waitFor();
    const result = (await api(`/v1/jobs/${id}/results`)).body;
    const bands = result.receivers[0].third_octave.frequency.length;
    const marks = await card.locator('g.series[data-series="total"] circle.pt').count();
    expect(name + '/bands', bands >= 10 && marks === bands, `${marks} band markers drawn, the result has ${bands} bands`);
    /* VdB: the page's conversion against the service's own vdb_total */
    await page.selectOption('#results-controls-unit', 'vdb');
    await page.fill('#results-controls-limit', '40');
    await page.press('#results-controls-limit', 'Tab');
    const limits = await page.locator('#results-plots .plot-card[data-plot="levels"] .hline').count();
    const label = await page.locator('#results-plots .plot-card[data-plot="levels"] figure > svg').textContent();
    await shot('results-passby');
    const csv = await download(page.locator('#results-plots .plot-card[data-plot="levels"] button', {hasText: 'CSV'}));
    const rows = csv.text.trim().split('\n').slice(1).map(r => r.split(',').map(Number));
    const want = result.receivers[0].third_octave.vdb_total;
    const worst = Math.max(...rows.map((r, k) => Math.abs(r[1] - want[k])));
    /* 1e-9 dB: both are the same double arithmetic on the same band mean square, up to rounding */
    expect(name + '/vdb', rows.length === bands && worst < 1e-9 && /VdB/.test(label) && limits === 1,
           `${rows.length} rows, largest |page − service| VdB ${worst}, limit lines ${limits}`);
    const served = await download(page.getByRole('button', {name: 'Download CSV (from the service)'}));
    expect(name + '/service_csv', served.text.startsWith('series,') && served.text.split('\n').length > bands,
           `${served.name}: ${served.text.slice(0, 60)}`);
});

/* a pass-by of one wagon on a Winkler bed: the dynamic wheel-rail forces (a second; no ground) */
await check('passby/wheel_rail_forces_on_winkler_bed', async name => {
    await startFrom(Object.keys(presets.examples).find(n => presets.examples[n].kind === 'passby') || 'new passby');
    await page.selectOption('#composer select[aria-label="foundation"]', 'winkler');
    await page.selectOption('#composer select[aria-label="train from"]', 'vehicles');
    await page.selectOption('#composer select[aria-label="vehicle 1 preset"]', 'haa_wagon');
    await field('/train/vehicles/0/count').fill('1');
    await field('/frequency_range/0').fill('10');
    await field('/frequency_range/1').fill('12.5');
    const doc = JSON.parse(await page.inputValue('#json-doc'));
    if ('receivers' in doc) throw new Error('receivers kept on a Winkler bed');
    const id = await submitAndWait();
    const st = (await api(`/v1/jobs/${id}`)).body;
    if (st.status !== 'successful') throw new Error(`the job ended ${st.status}: ${JSON.stringify(st.error)}`);
    const card = page.locator('#results-plots .plot-card[data-plot="forces"]');
    await card.locator('figure > svg').waitFor();
    const result = (await api(`/v1/jobs/${id}/results`)).body;
    const lines = await card.locator('.legend li').count();
    const wheelsets = result.wheel_rail_forces.force_psd.length;
    await shot('results-passby-forces');
    expect(name, wheelsets > 0 && lines === wheelsets, `${lines} lines for ${wheelsets} wheelsets`);
});

await check('page/no_script_errors', async name => {
    const real = pageErrors.filter(e => !/status of (4\d\d)/.test(e)); /* refusals we caused on purpose */
    expect(name, real.length === 0, real.join(' | '));
});

await page.click('#tab-compose');
await startFrom('dispersion_softer_table_1_7');
await shot('compose');

await browser.close();
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
