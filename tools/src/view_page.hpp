#pragma once
// The live map's page (served by `navint view`): one self-contained HTML file that polls
// /snapshot and draws land, ships coloured by class, recognized intentions as arrows, plans,
// alerts and each naval vessel's threat level. No external resources: it works on a ship's LAN.

namespace navint::tools {

inline constexpr const char* kViewPage = R"navintpage(<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>navint — live map</title>
<style>
 body { margin: 0; font: 13px system-ui, sans-serif; display: flex; height: 100vh; background: #0b1d2a; color: #dde; }
 #wrap { flex: 1; position: relative; min-width: 0; }
 #map { position: absolute; left: 0; top: 0; width: 100%; height: 100%; }
 #side { width: 330px; padding: 10px; overflow-y: auto; background: #10283a; }
 h2 { font-size: 14px; margin: 12px 0 4px; color: #9cf; }
 .row { margin: 2px 0; } .hostile { color: #f77; } .plan { color: #fc5; font-weight: bold; }
 .bar { display: inline-block; height: 8px; background: #f55; vertical-align: middle; }
 #legend span { display: inline-block; margin-right: 8px; }
</style></head>
<body><div id="wrap"><canvas id="map"></canvas></div><div id="side">
<div id="status">waiting for the world…</div>
<h2>Threat per naval vessel</h2><div id="threats"></div>
<h2>Plans</h2><div id="plans">none</div>
<h2>Hostile intentions</h2><div id="hostile">none</div>
<h2>Alerts</h2><div id="alerts">none</div>
<h2>Classes</h2><div id="legend"></div>
</div>
<script>
const colours = { navy: "#4af", merchant: "#ccc", tanker: "#b96", passenger: "#8e8", fishing: "#dd6",
  small_boat: "#f66", tug: "#c8f", pleasure: "#6dd", unknown: "#999" };
const canvas = document.getElementById("map"), ctx = canvas.getContext("2d");
let snap = null;
document.getElementById("legend").innerHTML =
  Object.entries(colours).map(([k, c]) => `<span style="color:${c}">■ ${k}</span>`).join("");
function esc(s) { return String(s).replace(/[&<>]/g, c => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;" })[c]); }
function draw() {
  canvas.width = canvas.clientWidth; canvas.height = canvas.clientHeight;
  ctx.fillStyle = "#0b1d2a"; ctx.fillRect(0, 0, canvas.width, canvas.height);
  if (!snap || !snap.map) return;
  const lo = snap.map.bounds_min, hi = snap.map.bounds_max;
  const s = Math.min(canvas.width / (hi.x_m - lo.x_m), canvas.height / (hi.y_m - lo.y_m));
  const X = x => (x - lo.x_m) * s, Y = y => canvas.height - (y - lo.y_m) * s;
  ctx.fillStyle = "#3a5a3a";
  for (const l of snap.map.land) {
    ctx.beginPath(); l.outline.forEach((p, i) => i ? ctx.lineTo(X(p.x_m), Y(p.y_m)) : ctx.moveTo(X(p.x_m), Y(p.y_m)));
    ctx.closePath(); ctx.fill();
  }
  const pos = {};
  for (const a of (snap.state ? snap.state.agents : [])) pos[a.id] = a;
  for (const p of (snap.intents || [])) {
    const a = pos[p.actor], t = pos[p.target]; if (!a || !t) continue;
    // Red: an approach or intercept toward a naval vessel; grey: every other intention.
    const navy = snap.agents[p.target] && snap.agents[p.target].class === "navy";
    const hostile = navy && (p.intention === "approach" || p.intention === "intercept");
    ctx.strokeStyle = ctx.fillStyle = hostile ? "rgba(255,90,90,0.95)" : "rgba(200,200,200,0.25)";
    ctx.lineWidth = hostile ? 2 : 1;
    const x0 = X(a.x_m), y0 = Y(a.y_m), x1 = X(t.x_m), y1 = Y(t.y_m), ang = Math.atan2(y1 - y0, x1 - x0);
    ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); ctx.stroke();
    const hx = x0 + 0.8 * (x1 - x0), hy = y0 + 0.8 * (y1 - y0);  // the arrowhead, short of the target
    ctx.beginPath(); ctx.moveTo(hx, hy);
    ctx.lineTo(hx - 9 * Math.cos(ang - 0.4), hy - 9 * Math.sin(ang - 0.4));
    ctx.lineTo(hx - 9 * Math.cos(ang + 0.4), hy - 9 * Math.sin(ang + 0.4)); ctx.closePath(); ctx.fill();
  }
  for (const a of (snap.state ? snap.state.agents : [])) {
    const info = snap.agents[a.id] || { class: "unknown", name: String(a.id) };
    const x = X(a.x_m), y = Y(a.y_m), h = a.heading_rad, r = info.class === "navy" ? 9 : 6;
    ctx.fillStyle = colours[info.class] || "#999";
    ctx.beginPath();
    ctx.moveTo(x + r * Math.sin(h), y - r * Math.cos(h));
    ctx.lineTo(x + r * 0.6 * Math.sin(h + 2.5), y - r * 0.6 * Math.cos(h + 2.5));
    ctx.lineTo(x + r * 0.6 * Math.sin(h - 2.5), y - r * 0.6 * Math.cos(h - 2.5));
    ctx.closePath(); ctx.fill();
    if (info.class === "navy") { ctx.fillStyle = "#cde"; ctx.fillText(info.name, x + 10, y - 8); }
  }
}
function name(id) { const a = snap.agents[id]; return a ? `${esc(a.name)} (${id})` : String(id); }
function side() {
  const st = snap.state;
  document.getElementById("status").textContent = st
    ? `t=${st.sim_time_s.toFixed(1)} s · frame ${st.frame} · ships: ${st.agents.length} · intentions: ${(snap.intents || []).length}`
    : "waiting for the world…";
  const threats = (snap.high && snap.high.threats) || [];
  const top = Math.max(1, ...threats.map(t => t.level));
  document.getElementById("threats").innerHTML = threats.length ? threats.map(t =>
    `<div class="row">${name(t.vessel)} ${t.level.toFixed(1)} <span class="bar" style="width:${Math.round(150 * t.level / top)}px"></span></div>`).join("") : "no planner output";
  const plans = (snap.high && snap.high.plans) || [];
  document.getElementById("plans").innerHTML = plans.length ? plans.map(p =>
    `<div class="row plan">${esc(p.plan)} against ${name(p.target)} by ${p.members.map(name).join(", ")}</div>`).join("") : "none";
  const hostile = (snap.intents || []).filter(p => (p.intention === "approach" || p.intention === "intercept") &&
    snap.agents[p.target] && snap.agents[p.target].class === "navy");
  document.getElementById("hostile").innerHTML = hostile.length ? hostile.map(p =>
    `<div class="row hostile">${name(p.actor)} ${p.intention} ${name(p.target)}</div>`).join("") : "none";
  document.getElementById("alerts").innerHTML = (snap.alerts || []).length ? snap.alerts.slice().reverse().map(a =>
    `<div class="row">t=${a.sim_time_s.toFixed(0)} s ${esc(a.kind)}${a.active ? "" : " ended"}: ${esc(a.text)}</div>`).join("") : "none";
}
async function poll() {
  try { const r = await fetch("/snapshot"); snap = await r.json(); draw(); side(); } catch (e) {}
  setTimeout(poll, 200);
}
window.addEventListener("resize", draw);
poll();
</script></body></html>
)navintpage";

}  // namespace navint::tools
