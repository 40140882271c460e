// The page: picks a case, turns sliders into KEY=VALUE overrides (the CLI's --set),
// asks the worker to run, draws the results. No physics here; every figure shown
// comes from the library (crates/stickslip-web) through the worker.
import { drawChart } from './plot.js';

// ---------------------------------------------------------------- worker calls
const worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
let nextId = 1;
const waiting = new Map();
worker.onmessage = (e) => {
  const done = waiting.get(e.data.id);
  waiting.delete(e.data.id);
  if (done) done(e.data);
};
worker.onerror = (e) => showError(`the worker failed: ${e.message || e}`);
function call(type, body = {}) {
  const id = nextId++;
  return new Promise((resolve) => {
    waiting.set(id, resolve);
    worker.postMessage({ id, type, ...body });
  });
}

// ---------------------------------------------------------------- parameters
// The sliders: each one is a case key, set through the override mechanism. `from`
// reads the case's value from the resolved case (JSON of CaseSpec); `limits` may
// narrow the range or disable the slider for a case (returning a reason).
const SLIDERS = [
  {
    key: 'friction.static_coefficient', label: 'μ, static friction coefficient', unit: '',
    min: 0.05, max: 1.0, step: 0.01, digits: 2,
    from: (c) => c.friction.static_coefficient,
    note: (c) => (c.friction.interval?.length ? 'outside the case\'s friction intervals' : ''),
  },
  {
    key: 'friction.dynamic_ratio', label: 'f_rat, dynamic / static friction', unit: '',
    min: 0.3, max: 1.0, step: 0.01, digits: 2,
    from: (c) => c.friction.dynamic_ratio,
    note: (c) => (c.friction.interval?.some((i) => i.dynamic_ratio != null) ? 'outside intervals with their own f_rat' : ''),
  },
  {
    key: 'friction.threshold_speed_rad_s', label: 'ω_c, stick threshold speed', unit: 'rad/s',
    min: 0.05, max: 5.0, step: 0.05, digits: 2,
    from: (c) => c.friction.threshold_speed_rad_s,
  },
  {
    key: 'top_drive.setpoint_rpm', label: 'setpoint', unit: 'rpm',
    min: 0, max: 200, step: 1, digits: 0,
    from: (c) => c.top_drive.setpoint_rpm,
    disabled: (c) => (c.top_drive.setpoint_rpm == null
      ? 'the case gives a setpoint schedule (top_drive.setpoint_schedule)' : ''),
  },
  {
    key: 'well.bit_depth_m', label: 'bit depth', unit: 'm',
    min: 100, max: 5000, step: 10, digits: 0,
    from: (c) => c.well.bit_depth_m,
    // The section without length_m fills to surface; the survey must reach the bit.
    limits: (c) => {
      const fixed = c.string.reduce((s, x) => s + (x.length_m ?? 0), 0);
      const last = c.well.survey.length ? c.well.survey[c.well.survey.length - 1][0] : Infinity;
      return { min: Math.ceil((fixed + 50) / 10) * 10, max: Math.floor(last) };
    },
    disabled: (c) => (c.string.every((x) => x.length_m != null)
      ? 'every string section has a length_m: none fills to surface' : ''),
  },
];
// Keys taking one of a set of words; a control appears only if the case format of
// this build knows the key (the library is asked, `choices`). `top_drive.controller`
// is the hook for the top-drive controllers: it shows up once the case loader accepts
// the key, with the values the loader lists.
const CHOICES = [
  { key: 'top_drive.controller', label: 'top-drive controller', from: (c) => c.top_drive?.controller },
  { key: 'simulation.scheme', label: 'numerical scheme', from: (c) => c.simulation?.scheme },
];

// ---------------------------------------------------------------- state
const state = {
  name: '', // the case file's name, as messages give it
  text: '', // its text
  example: null, // the example's file name, if it is one
  files: [], // files the case may name: [{name, text}]
  base: null, // the case as resolved without overrides
  values: {}, // key -> value text (the override's VALUE), for changed keys only
  generation: 0,
};
let examples = [];
let lastResult = null;
const $ = (id) => document.getElementById(id);

function sets() {
  return Object.entries(state.values).map(([k, v]) => `${k}=${v}`);
}

/** A slider value as a TOML float (always with a decimal point). */
function tomlFloat(v, digits) {
  const s = v.toFixed(Math.max(digits, 1));
  return s.replace(/(\.\d*?[1-9])0+$/, '$1').replace(/\.0+$/, '.0');
}

// ---------------------------------------------------------------- URL state
function base64url(bytes) {
  let s = '';
  for (const b of bytes) s += String.fromCharCode(b);
  return btoa(s).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}
function fromBase64url(text) {
  const s = atob(text.replace(/-/g, '+').replace(/_/g, '/'));
  return Uint8Array.from(s, (c) => c.charCodeAt(0));
}
async function pack(text) {
  const stream = new Blob([text]).stream().pipeThrough(new CompressionStream('deflate-raw'));
  return base64url(new Uint8Array(await new Response(stream).arrayBuffer()));
}
async function unpack(text) {
  const stream = new Blob([fromBase64url(text)]).stream().pipeThrough(new DecompressionStream('deflate-raw'));
  return new Response(stream).text();
}
let packedText = null; // the pasted case, packed, for the URL
async function writeUrl() {
  const p = new URLSearchParams();
  if (state.example) p.set('example', state.example);
  else {
    packedText ??= await pack(state.text);
    p.set('name', state.name);
    p.set('case', packedText);
  }
  for (const s of sets()) p.append('set', s);
  history.replaceState(null, '', `#${p.toString()}`);
}

// ---------------------------------------------------------------- loading a case
async function loadExampleList() {
  const r = await fetch('examples/index.json');
  examples = await r.json();
  const select = $('example');
  select.innerHTML = '';
  for (const e of examples) {
    const o = document.createElement('option');
    o.value = e.file;
    o.textContent = `${e.file}: ${e.title}`;
    select.append(o);
  }
  const o = document.createElement('option');
  o.value = '';
  o.textContent = '(your own case)';
  select.append(o);
}

async function exampleCase(file) {
  const e = examples.find((x) => x.file === file);
  if (!e) throw new Error(`no example ${file}`);
  const text = await (await fetch(`examples/${file}`)).text();
  const files = [];
  for (const f of e.files || []) {
    files.push({ name: f, text: await (await fetch(`examples/${f}`)).text() });
  }
  return { name: `examples/${file}`, text, files, example: file };
}

/** Make `c` the current case; `values` are overrides to start from. */
async function setCase(c, values = {}) {
  state.generation++;
  Object.assign(state, { name: c.name, text: c.text, files: c.files, example: c.example ?? null });
  packedText = null;
  $('example').value = state.example ?? '';
  $('case-text').value = c.text;
  const body = { name: state.name, text: state.text, sets: [], files: state.files };
  const resolved = await call('resolve', body);
  if (!resolved.ok) {
    state.base = null;
    state.values = {};
    buildControls();
    showError(resolved.error);
    updateCli();
    await writeUrl();
    return;
  }
  state.base = resolved.spec;
  state.values = {};
  const known = await call('choices', { ...body, keys: CHOICES.map((x) => x.key) });
  state.choices = known.choices;
  buildControls();
  for (const [k, v] of Object.entries(values)) setValue(k, v);
  scheduleRun();
}

// ---------------------------------------------------------------- controls
function buildControls() {
  const box = $('sliders');
  box.innerHTML = '';
  const c = state.base;
  if (!c) return;
  for (const s of SLIDERS) {
    const value = s.from(c);
    const off = s.disabled?.(c) || '';
    const lim = s.limits ? s.limits(c) : {};
    const min = Math.min(lim.min ?? s.min, value ?? Infinity);
    const max = Math.max(lim.max ?? s.max, value ?? -Infinity);
    const div = document.createElement('div');
    div.className = 'slider';
    div.dataset.key = s.key;
    const id = `s-${s.key.replace(/[^a-z0-9]/gi, '-')}`;
    div.innerHTML = `<div class="head"><label for="${id}">${s.label}${s.unit ? ` (${s.unit})` : ''}</label>
      <span class="value"></span></div>
      <input id="${id}" type="range" min="${min}" max="${max}" step="${s.step}">
      <div class="why"></div>`;
    const input = div.querySelector('input');
    const shown = div.querySelector('.value');
    input.value = value ?? min;
    shown.textContent = value == null ? '–' : Number(value).toFixed(s.digits);
    input.disabled = Boolean(off);
    div.querySelector('.why').textContent = off || s.note?.(c) || '';
    input.addEventListener('input', () => {
      const v = parseFloat(input.value);
      shown.textContent = v.toFixed(s.digits);
      if (Math.abs(v - value) < s.step / 2) delete state.values[s.key];
      else state.values[s.key] = tomlFloat(v, s.digits);
      div.classList.toggle('changed', s.key in state.values);
      scheduleRun();
    });
    box.append(div);
  }
  const cbox = $('choices');
  cbox.innerHTML = '';
  for (const ch of CHOICES) {
    const words = state.choices?.[ch.key] || [];
    if (!words.length) continue;
    const current = ch.from(c) ?? words[0];
    const label = document.createElement('label');
    label.textContent = `${ch.label} (${ch.key})`;
    const select = document.createElement('select');
    select.dataset.key = ch.key;
    for (const w of words) {
      const o = document.createElement('option');
      o.value = w;
      o.textContent = w;
      select.append(o);
    }
    select.value = current;
    select.addEventListener('change', () => {
      if (select.value === current) delete state.values[ch.key];
      else state.values[ch.key] = select.value;
      scheduleRun();
    });
    label.append(select);
    cbox.append(label);
  }
}

/** Set a control from an override (the URL's `set=KEY=VALUE`). */
function setValue(key, value) {
  state.values[key] = value;
  const slider = document.querySelector(`.slider[data-key="${key}"]`);
  if (slider) {
    const s = SLIDERS.find((x) => x.key === key);
    slider.querySelector('input').value = value;
    slider.querySelector('.value').textContent = Number(value).toFixed(s.digits);
    slider.classList.add('changed');
  }
  const select = document.querySelector(`#choices select[data-key="${key}"]`);
  if (select) select.value = value;
}

// ---------------------------------------------------------------- running
let busy = false;
let pending = false;
function scheduleRun() {
  pending = true;
  writeUrl();
  updateCli();
  if (!busy) pump();
}
async function pump() {
  while (pending) {
    pending = false;
    busy = true;
    setStatus('running…', true);
    const generation = state.generation;
    const body = { name: state.name, text: state.text, sets: sets(), files: state.files };
    const result = await call('run', body);
    busy = false;
    if (generation !== state.generation) continue;
    if (!result.ok) {
      setStatus('');
      showError(result.error);
      continue;
    }
    lastResult = result;
    hideError();
    const drawStart = performance.now();
    show(result);
    window.stickslipLastRun.showMs = performance.now() - drawStart;
    const r = result.summary.run;
    setStatus(`${r.simulated_s.toFixed(0)} s simulated on ${r.cells} cells in ${result.runMs.toFixed(0)} ms (WebAssembly, in a Web Worker)`);
    document.body.dataset.runs = String(Number(document.body.dataset.runs || 0) + 1);
  }
}

function updateCli() {
  const q = (s) => (/^[\w.=\-[\]/]+$/.test(s) ? s : `'${s}'`);
  const file = state.example ? `examples/${state.example}` : state.name;
  $('cli').textContent = ['stickslip simulate', q(file), '--out out/web', ...sets().map((s) => `--set ${q(s)}`)].join(' ');
}

function setStatus(text, isBusy = false) {
  $('status').textContent = text;
  $('status').classList.toggle('busy', isBusy);
}
function showError(message) {
  const e = $('error');
  e.textContent = `error: ${message}`;
  e.hidden = false;
  document.body.dataset.state = 'error';
  // What is still shown is of the last run that worked: dimmed, and said so.
  const stale = lastResult !== null;
  for (const id of ['plots', 'summary', 'title']) $(id).classList.toggle('stale', stale);
  if (stale) setStatus(`below: the last run that worked (${lastResult.summary.case_file})`);
  // Point at the line in the case text, when the message names one of the case file.
  const at = message.match(/^([^,\n]+), line (\d+)/);
  const area = $('case-text');
  if (at && at[1] === state.name && area.value === state.text) {
    const lines = area.value.split('\n');
    const line = Math.min(Number(at[2]), lines.length) - 1;
    const start = lines.slice(0, line).reduce((n, l) => n + l.length + 1, 0);
    area.setSelectionRange(start, start + lines[line].length);
    area.scrollTop = Math.max(0, (line - 3) * (parseFloat(getComputedStyle(area).lineHeight) || 16));
  }
}
function hideError() {
  $('error').hidden = true;
  document.body.dataset.state = 'ok';
  for (const id of ['plots', 'summary', 'title']) $(id).classList.remove('stale');
}

// ---------------------------------------------------------------- drawing
const COLORS = {
  td: '#1f5fa8', bit: '#d9480f', setpoint: '#777', torque: '#1f5fa8', breakOff: '#222',
  hook: '#2b8a3e', wob: '#5f3dc4', tob: '#c2255c',
};
const RAMP = ['#4c78a8', '#72b7b2', '#54a24b', '#b79f00', '#f58518', '#e45756', '#b279a2', '#9d755d'];
const kN = (a) => a.map((v) => v / 1e3);
const mm = (a) => a.map((v) => v * 1e3);

function drawAll(result) {
  const { trend, summary, profiles, md_m: md, breakOff } = result;
  const time = { label: 'time (s)', min: trend.time_s[0], max: trend.time_s[trend.time_s.length - 1] };
  drawChart($('trend-speed'), {
    title: 'Top-drive and bit speed',
    x: time,
    y: { label: 'speed (rpm)' },
    series: [
      { x: trend.time_s, y: trend.setpoint_rpm, label: 'setpoint', color: COLORS.setpoint, dash: [2, 3], width: 1 },
      { x: trend.time_s, y: trend.top_drive_speed_rpm, label: 'top drive', color: COLORS.td },
      { x: trend.time_s, y: trend.bit_speed_rpm, label: 'bit', color: COLORS.bit },
    ],
  });
  drawChart($('trend-torque'), {
    title: 'Motor torque',
    x: time,
    y: { label: 'torque (kN m)' },
    series: [{ x: trend.time_s, y: kN(trend.motor_torque_nm), label: 'motor torque', color: COLORS.torque }],
    hlines: [{ y: summary.break_off_torque_nm / 1e3, label: 'break-off torque τ̄(0)', color: COLORS.breakOff, dash: [6, 4] }],
  });
  // Along the string: the x axis, a series for each snapshot, a dashed reference
  // (kilo-units, at the top, the cell centres and the bit).
  const along = {
    depth: { label: 'measured depth (m)', min: 0, max: breakOff.md_m[breakOff.md_m.length - 1] },
    snapshots: (value) => profiles.map((p, i) => ({ x: md, y: value(p), color: RAMP[i % RAMP.length], label: `t = ${+p.time_s.toFixed(1)} s` })),
    reference: (values, label) => ({ x: breakOff.md_m, y: kN(values), color: COLORS.breakOff, dash: [6, 4], label }),
  };
  drawChart($('profile-torque'), {
    title: 'Torque along the string',
    x: along.depth,
    y: { label: 'torque (kN m)' },
    series: [...along.snapshots((p) => kN(p.torque_nm)), along.reference(breakOff.torque_nm, 'break-off τ̄(x)')],
  });
  drawChart($('profile-speed'), {
    title: 'Speed along the string',
    x: along.depth,
    y: { label: 'speed (rpm)' },
    series: along.snapshots((p) => p.speed_rpm),
  });
  drawAxial(result, time, along);
}

/** The charts of a coupled run (trend.csv's axial columns, the axial force along the
 * string); hidden for torsion alone. Shown before drawing: a hidden canvas has no size. */
function drawAxial(result, time, along) {
  const { trend, axial, summary, breakOff } = result;
  const drilling = Boolean(axial && summary.resolved.axial?.bit_rock);
  $('axial-trend').hidden = !axial;
  $('profile-force').hidden = !axial;
  $('bit-trend').hidden = !drilling;
  if (!axial) return;
  const t = trend.time_s;
  const hanging = breakOff.hanging_tension_n[0] / 1e3;
  drawChart($('trend-hook'), {
    title: 'Hook load',
    x: time,
    y: { label: 'hook load (kN)' },
    series: [{ x: t, y: kN(axial.hook_load_n), label: 'hook load', color: COLORS.hook }],
    hlines: [{ y: hanging, label: `static, hanging off bottom (${hanging.toFixed(0)} kN)`, color: COLORS.breakOff, dash: [6, 4] }],
  });
  drawChart($('trend-axial-speed'), {
    title: 'Bit axial speed (down +)',
    x: time,
    y: { label: 'speed (mm/s)' },
    series: [
      { x: t, y: mm(axial.block_speed_m_s), label: 'block', color: COLORS.setpoint, dash: [2, 3], width: 1 },
      { x: t, y: mm(axial.bit_axial_speed_m_s), label: 'bit', color: COLORS.bit },
    ],
  });
  if (drilling) {
    // Each against the closed-form steady drilling at the end's block speed and
    // setpoint, if there is one.
    const steady = summary.resolved.axial.bit_rock.steady;
    const charts = [
      ['trend-wob', 'Weight on bit', 'weight (kN)', axial.weight_on_bit_n, COLORS.wob, steady?.weight_on_bit_n],
      ['trend-tob', 'Torque on bit', 'torque (kN m)', axial.torque_on_bit_nm, COLORS.tob, steady?.torque_on_bit_nm],
    ];
    for (const [id, title, label, values, color, level] of charts) {
      drawChart($(id), {
        title,
        x: time,
        y: { label },
        series: [{ x: t, y: kN(values), label: title.toLowerCase(), color }],
        hlines: level == null ? [] : [{ y: level / 1e3, label: 'steady drilling', color: COLORS.breakOff, dash: [6, 4] }],
      });
    }
  }
  drawChart($('profile-force'), {
    title: 'Axial force along the string (tension +)',
    x: along.depth,
    y: { label: 'tension (kN)' },
    series: [
      ...along.snapshots((p) => kN(p.axial_force_n)),
      along.reference(breakOff.hanging_tension_n, 'static, hanging off bottom'),
    ],
  });
}

const fmt = {
  s: (v) => (v == null ? '–' : `${v.toFixed(2)} s`),
  kNm: (v) => (v == null ? '–' : `${(v / 1e3).toFixed(2)} kN m`),
  kN: (v) => (v == null ? '–' : `${(v / 1e3).toFixed(1)} kN`),
  rpm: (v) => (v == null ? '–' : `${(v * 60 / (2 * Math.PI)).toFixed(1)} rpm`),
  num: (v, d = 2) => (v == null ? '–' : v.toFixed(d)),
  pct: (v) => (v == null ? '–' : `${(100 * v).toFixed(0)} %`),
};

/** A coupled run's axial model as `resolved.axial` of summary.json has it; none for
 * torsion alone. */
function axialRows(r) {
  const x = r.axial;
  if (!x) return [];
  // The block moves at a prescribed speed, or holds a hook load (one of the two).
  const top = (rows, name, unit, scale, [one, range]) => {
    const v = rows.map(([, y]) => y * scale);
    return v.length === 1
      ? ['x-block', name, `${fmt.num(v[0], one)} ${unit}`]
      : ['x-block', `${name} schedule`, `${fmt.num(Math.min(...v), range)} to ${fmt.num(Math.max(...v), range)} ${unit}`];
  };
  const rows = [
    ['group', 'Axial model', '[hoist], model.md §9'],
    ['x-hook', 'hanging hook load (static)', fmt.kN(r.loads.hook_load_n)],
    x.block_speed_m_per_h
      ? top(x.block_speed_m_per_h, 'block speed (down +)', 'm/h', 1, [1, 0])
      : top(x.hook_load_n, 'hook load held', 'kN', 1e-3, [1, 1]),
    ['x-damping', 'axial damping k_a', x.damping_per_s ? `${x.damping_per_s} 1/s` : 'none'],
    ['x-wave', 'axial wave speed, top', `${fmt.num(x.sections[0].wave_speed_m_s, 0)} m/s`],
    ['x-courant', 'axial Courant number (max)', fmt.num(Math.max(...x.sections.map((s) => s.courant)), 3)],
  ];
  if (x.jsv19) rows.push(['x-mode', 'equations', 'JSV19 compatibility (§11)']);
  if (x.bit_rock) {
    const st = x.bit_rock.steady;
    rows.push(['group', 'Steady drilling', st ? 'closed form, §10' : 'none: block or setpoint not > 0']);
    if (st) {
      rows.push(
        ['x-rop', 'ROP, rotary speed', `${fmt.num(st.rop_m_per_h, 1)} m/h, ${fmt.num(st.rpm, 0)} rpm`],
        ['x-doc', 'depth of cut', `${fmt.num(st.depth_of_cut_m * 1e3, 2)} mm/rev`],
        ['x-wob', 'weight on bit', fmt.kN(st.weight_on_bit_n)],
        ['x-tob', 'torque on bit', fmt.kNm(st.torque_on_bit_nm)],
      );
    }
  }
  return rows;
}

function show(result) {
  drawAll(result);
  const { summary: s } = result;
  const m = s.metrics;
  const a = s.analysis;
  $('title').textContent = s.title;
  const rows = [
    ['group', 'Observed', m ? `${m.window_start_s.toFixed(1)}–${m.window_end_s.toFixed(1)} s` : 'trend too short'],
    ['m-stick-slip', 'stick-slip', m ? (m.stick_slip ? 'yes' : 'no') : '–'],
    ['m-period', 'period', fmt.s(m?.period_s)],
    ['m-period-events', '  from bit events', fmt.s(m?.period_events_s)],
    ['m-period-acf', '  from torque autocorrelation', fmt.s(m?.period_autocorrelation_s)],
    ['m-torque-max', 'motor torque max', fmt.kNm(m?.motor_torque_max_nm)],
    ['m-torque-min', 'motor torque min', fmt.kNm(m?.motor_torque_min_nm)],
    ['m-amplitude', 'motor torque amplitude', fmt.kNm(m?.motor_torque_amplitude_nm)],
    ['m-severity', 'severity', fmt.num(m?.severity)],
    ['m-bit-max', 'peak bit speed', fmt.rpm(m?.bit_speed_max_rad_s)],
    ['m-stuck', 'time stuck', fmt.pct(m?.stuck_fraction)],
    ['group', 'Predicted', 'paper eqs. 27-39'],
    ['a-period', 'period (eq. 35)', fmt.s(a.predicted_period_s)],
    ['a-regime', 'regime', a.regime],
    ['a-break-off', 'break-off torque (eq. 27)', fmt.kNm(a.break_off_torque_nm)],
    ['a-amplitude', 'torque amplitude (eq. 39)', fmt.kNm(a.torque_amplitude_nm)],
    ['a-tfp', 'fundamental period t_fp', fmt.s(a.fundamental_period_s)],
    ['a-tbu', 'build-up time t_bu (eq. 34)', fmt.s(a.buildup_time_s)],
    ...axialRows(s.resolved),
    ['group', 'Run', ''],
    ['r-cells', 'cells, time step', `${s.run.cells}, ${s.run.dt_s.toExponential(2)} s`],
    ['r-time', 'run time in this browser', `${result.runMs.toFixed(0)} ms`],
  ];
  const body = $('summary-table').querySelector('tbody');
  body.innerHTML = '';
  for (const [id, label, value] of rows) {
    const tr = document.createElement('tr');
    const th = document.createElement('th');
    const td = document.createElement('td');
    th.textContent = label;
    td.textContent = value;
    if (id === 'group') tr.className = 'group';
    else td.id = id;
    tr.append(th, td);
    body.append(tr);
  }
  const warnings = $('warnings');
  warnings.innerHTML = '';
  for (const w of a.warnings) {
    const li = document.createElement('li');
    li.textContent = w.kind === 'negative-motor-torque'
      ? `f_rat ${w.dynamic_ratio.toFixed(3)} is below 0.5: expect negative motor torque (eq. 30 minimum ${(w.min_torque_nm / 1e3).toFixed(1)} kN m)`
      : w.kind;
    warnings.append(li);
  }
  window.stickslipLastRun = { runMs: result.runMs, summary: s };
}

// ---------------------------------------------------------------- downloads
function download(name, text, type) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([text], { type }));
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}
function stem() {
  return state.name.split('/').pop().replace(/\.toml$/, '') || 'case';
}

// ---------------------------------------------------------------- wiring
async function start() {
  await loadExampleList();
  $('example').addEventListener('change', async () => {
    const file = $('example').value;
    if (file) await setCase(await exampleCase(file));
    else $('case-editor').open = true;
  });
  $('run-text').addEventListener('click', async () => {
    const text = $('case-text').value;
    // An edited example is no longer the example: it is the user's own case file.
    const same = state.example && text === state.text;
    if (same) return scheduleRun();
    const name = state.example ? 'case.toml' : state.name || 'case.toml';
    await setCase({ name, text, files: state.files, example: null });
  });
  $('upload').addEventListener('change', async (e) => {
    const all = [...e.target.files];
    const toml = all.find((f) => f.name.endsWith('.toml')) || all[0];
    if (!toml) return;
    const files = [];
    for (const f of all) if (f !== toml) files.push({ name: f.name, text: await f.text() });
    await setCase({ name: toml.name, text: await toml.text(), files, example: null });
    $('case-editor').open = true;
  });
  $('reset').addEventListener('click', () => {
    state.values = {};
    buildControls();
    scheduleRun();
  });
  $('dl-case').addEventListener('click', async () => {
    const r = await call('case-toml');
    if (r.ok) download(`${stem()}-web.toml`, r.text, 'application/toml');
  });
  $('dl-csv').addEventListener('click', async () => {
    const r = await call('trend-csv');
    if (r.ok) download('trend.csv', r.text, 'text/csv');
  });
  $('share').addEventListener('click', async () => {
    await writeUrl();
    try {
      await navigator.clipboard.writeText(location.href);
      setStatus('link copied');
    } catch {
      setStatus(`link: ${location.href}`);
    }
  });
  let resizeTimer = 0;
  window.addEventListener('resize', () => {
    clearTimeout(resizeTimer);
    resizeTimer = setTimeout(() => lastResult && drawAll(lastResult), 100);
  });

  // A link pasted into this tab changes only the hash: open its view. (The page's own
  // updates use history.replaceState, which fires no hashchange.)
  window.addEventListener('hashchange', () => location.reload());

  // The view in the URL: #example=FILE or #name=NAME&case=PACKED, then set=KEY=VALUE...
  const p = new URLSearchParams(location.hash.slice(1));
  const values = {};
  for (const s of p.getAll('set')) {
    const i = s.indexOf('=');
    if (i > 0) values[s.slice(0, i)] = s.slice(i + 1);
  }
  try {
    if (p.get('case')) {
      const text = await unpack(p.get('case'));
      await setCase({ name: p.get('name') || 'case.toml', text, files: [], example: null }, values);
    } else {
      await setCase(await exampleCase(p.get('example') || examples[0].file), values);
    }
  } catch (e) {
    showError(`cannot open the view in the link: ${e.message || e}`);
  }
}

start();
