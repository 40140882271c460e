// The Web Worker that runs the model: it loads the WebAssembly build of
// crates/stickslip-web and answers the page's requests, one at a time, so that the
// page stays responsive while a run goes on. No physics here: the binding loads the
// case (with the same KEY=VALUE overrides as `stickslip simulate --set`), runs it,
// and computes the metrics and the analysis.
import init, { Run, check, choices, resolve } from './pkg/stickslip_web.js';

const ready = init();
let last = null; // the last successful Run, for the downloads

function reply(id, body, transfer = []) {
  postMessage({ id, ...body }, transfer);
}

async function handle(msg) {
  const t0 = performance.now();
  await ready;
  const { id, type } = msg;
  const names = (msg.files || []).map((f) => f.name);
  const texts = (msg.files || []).map((f) => f.text);
  if (type === 'run') {
    let run;
    const start = performance.now();
    try {
      run = new Run(msg.name, msg.text, msg.sets, names, texts);
    } catch (e) {
      reply(id, { ok: false, error: String(e) });
      return;
    }
    // Time of the run itself: loading the case, the time loop, metrics, analysis.
    const runMs = performance.now() - start;
    const trend = {
      time_s: run.time_s(),
      top_drive_speed_rpm: run.top_drive_speed_rpm(),
      bit_speed_rpm: run.bit_speed_rpm(),
      setpoint_rpm: run.setpoint_rpm(),
      motor_torque_nm: run.motor_torque_nm(),
      surface_torque_nm: run.surface_torque_nm(),
    };
    // A coupled run ([hoist]): the block speed and the axial columns of trend.csv; null
    // for torsion alone.
    const axial = run.has_axial()
      ? {
        block_speed_m_s: run.block_speed_m_s(),
        bit_axial_speed_m_s: run.bit_axial_speed_m_s(),
        hook_load_n: run.hook_load_n(),
        weight_on_bit_n: run.weight_on_bit_n(),
        torque_on_bit_nm: run.torque_on_bit_nm(),
        depth_of_cut_m: run.depth_of_cut_m(),
      }
      : null;
    const md = run.profile_md_m();
    const profiles = [];
    for (let i = 0; i < run.profile_count(); i++) {
      profiles.push({
        time_s: run.profile_time_s(i),
        torque_nm: run.profile_torque_nm(i),
        speed_rpm: run.profile_speed_rpm(i),
        ...(axial && { axial_force_n: run.profile_axial_force_n(i) }),
      });
    }
    // The hanging tension: with the break-off torque's depths, the reference of the
    // axial force profiles.
    const breakOff = {
      md_m: run.break_off_md_m(),
      torque_nm: run.break_off_nm(),
      hanging_tension_n: run.hanging_tension_n(),
    };
    const summary = JSON.parse(run.summary_json());
    if (last) last.free();
    last = run;
    const transfer = [
      ...Object.values(trend).map((a) => a.buffer),
      ...Object.values(axial || {}).map((a) => a.buffer),
      md.buffer,
      ...profiles.flatMap((p) => [p.torque_nm, p.speed_rpm, p.axial_force_n].filter(Boolean).map((a) => a.buffer)),
      ...Object.values(breakOff).map((a) => a.buffer),
    ];
    reply(
      id,
      {
        ok: true,
        summary,
        trend,
        axial,
        md_m: md,
        profiles,
        breakOff,
        runMs,
        totalMs: performance.now() - t0,
      },
      transfer,
    );
  } else if (type === 'resolve') {
    try {
      reply(id, { ok: true, spec: JSON.parse(resolve(msg.name, msg.text, msg.sets, names, texts)) });
    } catch (e) {
      reply(id, { ok: false, error: String(e) });
    }
  } else if (type === 'check') {
    const error = check(msg.name, msg.text, msg.sets, names, texts);
    reply(id, { ok: error === undefined, error });
  } else if (type === 'choices') {
    const out = {};
    for (const key of msg.keys) out[key] = choices(msg.name, msg.text, key);
    reply(id, { ok: true, choices: out });
  } else if (type === 'trend-csv') {
    reply(id, last ? { ok: true, text: last.trend_csv() } : { ok: false, error: 'no run yet' });
  } else if (type === 'case-toml') {
    reply(id, last ? { ok: true, text: last.case_toml() } : { ok: false, error: 'no run yet' });
  } else {
    reply(id, { ok: false, error: `unknown request ${type}` });
  }
}

// Requests are handled strictly in order.
let queue = Promise.resolve();
onmessage = (event) => {
  queue = queue.then(() =>
    handle(event.data).catch((e) => reply(event.data.id, { ok: false, error: String(e) })),
  );
};
