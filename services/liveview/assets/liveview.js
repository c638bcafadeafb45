// orcamesh live view: draws the messages of orcamesh_liveview's WebSocket (/ws). Two kinds:
//   scene  truth, estimates, commands, decisions, alarms (observe/live.hpp's layout)
//   mesh   topics' rates, deadline misses, isolation (observe::mesh_summary)
// Plain JavaScript, no library. State for scripts (the browser test) is kept on <body>:
// data-scenes / data-meshes (messages drawn), data-drones (names shown), data-stamp (newest
// mocap stamp), data-t (flight time, s), data-errors (errors caught on this page, also listed in
// #errors).
"use strict";

(function () {
  const COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22"];
  const CONTACT = { r: 0.3, h: 0.15 };  // m, the default contact ellipsoid (drawn to scale)
  const TRAIL = 300;                    // positions kept per drone (30 s at 10 Hz)
  const body = document.body;
  const trails = new Map();             // name -> [[x, y, z], ...]
  const colorOf = new Map();
  let bounds = null;                    // {x0, x1, y0, y1, z0, z1} of the truth: only grows, so the views
                                        // stay still (an estimate far off is drawn clipped)
  let scene = null;

  // ---- errors: every one is shown and counted -----------------------------------------------
  function reportError(text) {
    body.dataset.errors = String(Number(body.dataset.errors) + 1);
    const box = document.getElementById("errors");
    box.classList.remove("hidden");
    box.textContent += text + "\n";
  }
  window.addEventListener("error", (e) => reportError("error: " + e.message));
  window.addEventListener("unhandledrejection", (e) => reportError("unhandled rejection: " + e.reason));

  // ---- helpers -------------------------------------------------------------------------------
  const fmt = (v, d = 2) => (v === null || v === undefined || !isFinite(v) ? "–" : Number(v).toFixed(d));
  const norm = (v) => (v ? Math.hypot(v[0], v[1], v[2]) : NaN);
  function color(name) {
    if (!colorOf.has(name)) colorOf.set(name, COLORS[colorOf.size % COLORS.length]);
    return colorOf.get(name);
  }
  function cell(row, text, cls) {
    const td = document.createElement("td");
    td.textContent = text;
    if (cls) td.className = cls;
    row.appendChild(td);
    return td;
  }
  function grow(p) {
    const m = 1.0;
    if (!bounds) bounds = { x0: p[0] - 3, x1: p[0] + 3, y0: p[1] - 2, y1: p[1] + 2, z0: 0, z1: Math.max(3, p[2] + 1) };
    bounds.x0 = Math.min(bounds.x0, p[0] - m); bounds.x1 = Math.max(bounds.x1, p[0] + m);
    bounds.y0 = Math.min(bounds.y0, p[1] - m); bounds.y1 = Math.max(bounds.y1, p[1] + m);
    bounds.z0 = Math.min(bounds.z0, p[2] - m); bounds.z1 = Math.max(bounds.z1, p[2] + m);
  }

  // ---- one view: a canvas mapping two world axes (a, b) to pixels at one scale ----------------
  function View(canvas, a, b) {
    this.canvas = canvas; this.a = a; this.b = b;
  }
  // Pixels per metre and the origin's pixel; `scale` (px/m) when given, else the largest that
  // shows the bounds.
  View.prototype.fit = function (scale) {
    const c = this.canvas, dpr = window.devicePixelRatio || 1;
    const w = c.clientWidth, h = c.clientHeight;
    if (c.width !== Math.round(w * dpr) || c.height !== Math.round(h * dpr)) {
      c.width = Math.round(w * dpr); c.height = Math.round(h * dpr);
    }
    const ctx = c.getContext("2d");
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const k = ["x", "y", "z"];
    const lo = [bounds[k[this.a] + "0"], bounds[k[this.b] + "0"]], hi = [bounds[k[this.a] + "1"], bounds[k[this.b] + "1"]];
    const pad = 28;
    this.s = scale || Math.min((w - 2 * pad) / (hi[0] - lo[0]), (h - 2 * pad) / (hi[1] - lo[1]));
    this.cx = w / 2 - this.s * (lo[0] + hi[0]) / 2;
    this.cy = h / 2 + this.s * (lo[1] + hi[1]) / 2;
    this.w = w; this.h = h;
    return ctx;
  };
  View.prototype.px = function (p) { return [this.cx + this.s * p[this.a], this.cy - this.s * p[this.b]]; };
  View.prototype.grid = function (ctx) {
    ctx.clearRect(0, 0, this.w, this.h);
    ctx.strokeStyle = "#eceef1"; ctx.lineWidth = 1; ctx.fillStyle = "#888"; ctx.font = "11px sans-serif";
    const names = ["x", "y", "z"];
    for (let axis = 0; axis < 2; ++axis) {
      const world = axis === 0 ? this.a : this.b;
      const span = axis === 0 ? this.w : this.h;
      const first = Math.floor(((axis === 0 ? -this.cx : this.cy - span) / this.s));
      const last = Math.ceil(((axis === 0 ? this.w - this.cx : this.cy) / this.s));
      for (let v = first; v <= last; ++v) {
        const p = [0, 0, 0]; p[world] = v;
        const q = this.px(p);
        ctx.beginPath();
        if (axis === 0) { ctx.moveTo(q[0], 0); ctx.lineTo(q[0], this.h); } else { ctx.moveTo(0, q[1]); ctx.lineTo(this.w, q[1]); }
        ctx.stroke();
        if (axis === 0) ctx.fillText(v + "", q[0] + 2, this.h - 4); else ctx.fillText(v + "", 2, q[1] - 2);
      }
      ctx.fillText(names[world] + " (m)", axis === 0 ? this.w - 40 : 4, axis === 0 ? this.h - 16 : 12);
    }
  };
  View.prototype.arrow = function (ctx, from, vec, style, dashed) {
    if (!vec) return;
    const t = [from[0] + vec[0], from[1] + vec[1], from[2] + vec[2]];
    const p = this.px(from), q = this.px(t);
    const len = Math.hypot(q[0] - p[0], q[1] - p[1]);
    if (len < 1) return;
    ctx.strokeStyle = style; ctx.fillStyle = style; ctx.lineWidth = 2;
    ctx.setLineDash(dashed ? [5, 4] : []);
    ctx.beginPath(); ctx.moveTo(p[0], p[1]); ctx.lineTo(q[0], q[1]); ctx.stroke();
    ctx.setLineDash([]);
    const ang = Math.atan2(q[1] - p[1], q[0] - p[0]), head = Math.min(8, len / 2);
    ctx.beginPath(); ctx.moveTo(q[0], q[1]);
    ctx.lineTo(q[0] - head * Math.cos(ang - 0.4), q[1] - head * Math.sin(ang - 0.4));
    ctx.lineTo(q[0] - head * Math.cos(ang + 0.4), q[1] - head * Math.sin(ang + 0.4));
    ctx.closePath(); ctx.fill();
  };
  // The 2-sigma ellipse of the covariance block of this view's axes, centred at p.
  View.prototype.covariance = function (ctx, p, cov, style) {
    const a = this.a, b = this.b;
    const saa = cov[a][a], sbb = cov[b][b], sab = cov[a][b];
    if (![saa, sbb, sab].every(isFinite) || saa < 0 || sbb < 0) return;
    const mean = (saa + sbb) / 2, diff = Math.sqrt(((saa - sbb) / 2) ** 2 + sab * sab);
    const l1 = Math.max(mean + diff, 0), l2 = Math.max(mean - diff, 0);
    const theta = 0.5 * Math.atan2(2 * sab, saa - sbb);
    const q = this.px(p);
    ctx.strokeStyle = style; ctx.lineWidth = 1.2;
    ctx.beginPath();
    ctx.ellipse(q[0], q[1], Math.max(2 * Math.sqrt(l1) * this.s, 1), Math.max(2 * Math.sqrt(l2) * this.s, 1), -theta, 0, 2 * Math.PI);
    ctx.stroke();
  };
  View.prototype.draw = function (scale) {
    if (!scene || !bounds) return;
    const ctx = this.fit(scale);
    this.grid(ctx);
    const truth = new Map();
    for (const d of scene.drones) if (d.p) truth.set(d.name, d.p);
    // trails
    for (const [name, trail] of trails) {
      ctx.strokeStyle = color(name); ctx.globalAlpha = 0.35; ctx.lineWidth = 1.5;
      ctx.beginPath();
      trail.forEach((p, i) => { const q = this.px(p); if (i) ctx.lineTo(q[0], q[1]); else ctx.moveTo(q[0], q[1]); });
      ctx.stroke(); ctx.globalAlpha = 1;
    }
    for (const d of scene.drones) {
      if (!d.p) continue;
      const c = color(d.name), q = this.px(d.p);
      // contact ellipsoid to scale, and the drone's name
      const ry = this.b === 2 ? CONTACT.h : CONTACT.r;
      ctx.globalAlpha = d.stale ? 0.3 : 1;
      ctx.fillStyle = c + "33"; ctx.strokeStyle = c; ctx.lineWidth = 1.5;
      ctx.beginPath(); ctx.ellipse(q[0], q[1], CONTACT.r * this.s, ry * this.s, 0, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
      if (this.b === 1 && d.yaw_rad !== null) {  // heading, top view
        ctx.beginPath(); ctx.moveTo(q[0], q[1]);
        ctx.lineTo(q[0] + CONTACT.r * this.s * Math.cos(d.yaw_rad), q[1] - CONTACT.r * this.s * Math.sin(d.yaw_rad));
        ctx.stroke();
      }
      ctx.fillStyle = "#222"; ctx.font = "12px sans-serif";
      ctx.fillText(d.name, q[0] + CONTACT.r * this.s + 3, q[1] - CONTACT.r * this.s - 2);
      this.arrow(ctx, d.p, d.v, c, false);
      if (d.command) this.arrow(ctx, d.p, d.command.v, c, true);
      if (d.decision) for (const u of d.decision.corrections) this.arrow(ctx, d.p, u.u, "#d62728", false);
      // estimates of the others: where this drone believes they are, with 2 sigma
      for (const e of d.estimates) {
        const p = [d.p[0] + e.p_rel[0], d.p[1] + e.p_rel[1], d.p[2] + e.p_rel[2]];
        const r = this.px(p);
        ctx.strokeStyle = c; ctx.lineWidth = 2; ctx.setLineDash(e.tracked ? [] : [3, 3]);
        ctx.beginPath(); ctx.moveTo(r[0] - 5, r[1] - 5); ctx.lineTo(r[0] + 5, r[1] + 5);
        ctx.moveTo(r[0] - 5, r[1] + 5); ctx.lineTo(r[0] + 5, r[1] - 5); ctx.stroke();
        this.covariance(ctx, p, e.cov_p, c);
        ctx.setLineDash([]);
      }
      ctx.globalAlpha = 1;
    }
  };

  const views = [new View(document.getElementById("top"), 0, 1), new View(document.getElementById("side"), 0, 2)];
  // Both views at one scale, x centred alike, so that a drone is at the same x in both.
  function drawViews() {
    if (!scene || !bounds) return;
    views.forEach((v) => v.fit());
    const scale = Math.min(...views.map((v) => v.s));
    views.forEach((v) => v.draw(scale));
  }

  // ---- panels --------------------------------------------------------------------------------
  function drawDrones() {
    const tbody = document.querySelector("#drones tbody");
    tbody.replaceChildren();
    for (const d of scene.drones) {
      const tr = document.createElement("tr");
      if (d.stale) tr.className = "stale";
      const name = cell(tr, d.name);
      name.dataset.drone = d.name;
      const sw = document.createElement("span"); sw.className = "swatch"; sw.style.background = color(d.name);
      name.prepend(sw);
      cell(tr, d.p ? d.p.map((v) => fmt(v)).join(", ") : "no truth", "num");
      cell(tr, fmt(norm(d.v)), "num");
      cell(tr, d.command ? d.command.v.map((v) => fmt(v)).join(", ") : "–", "num");
      const u = d.decision ? Math.max(0, ...d.decision.corrections.map((c) => norm(c.u))) : NaN;
      cell(tr, fmt(u), "num");
      const mode = cell(tr, d.decision ? d.decision.mode : "–");
      if (d.decision && d.decision.hover) mode.className = "bad";
      cell(tr, d.estimates.map((e) => e.other + " " + fmt(norm(e.p_rel), 1) + " m" + (e.tracked ? "" : " (coasting)")).join("; ") || "none");
      tbody.appendChild(tr);
    }
  }
  function alarmText(a) {
    const what = a.kind === "collision" ? "COLLISION " + a.who : "failsafe hover " + a.who + " (" + a.reason + ")";
    return what + " at t = " + fmt(a.start_s, 1) + " s" + (a.end_s !== null ? ", until " + fmt(a.end_s, 1) + " s" : "");
  }
  function drawAlarms() {
    const list = document.getElementById("alarms");
    list.replaceChildren();
    const active = scene.alarms.active, log = scene.alarms.log.slice().reverse();
    for (const a of active) { const li = document.createElement("li"); li.className = "active"; li.textContent = alarmText(a); list.appendChild(li); }
    for (const a of log) { const li = document.createElement("li"); li.textContent = alarmText(a); list.appendChild(li); }
    if (!list.children.length) { const li = document.createElement("li"); li.className = "quiet"; li.textContent = "none"; list.appendChild(li); }
    const banner = document.getElementById("alarm-banner");
    banner.textContent = active.map(alarmText).join("   ·   ");
    banner.classList.toggle("hidden", active.length === 0);
  }
  function drawMesh(m) {
    const iso = document.getElementById("isolation");
    iso.textContent = "isolation: " + (m.isolation.ok ? "OK (" + m.isolation.control_participants + " control participants)"
      : m.isolation.violations.length ? "VIOLATED: " + m.isolation.violations.join("; ") : "nothing to check yet");
    iso.className = m.isolation.ok ? "ok" : m.isolation.violations.length ? "bad" : "unknown";
    document.getElementById("mesh-note").textContent = m.participants + " participants, measured " + fmt(m.measured_s, 0) +
      " s; rejected by the live view: " + m.liveview.rejected_samples;
    const tbody = document.querySelector("#topics tbody");
    tbody.replaceChildren();
    for (const t of m.topics) {
      const tr = document.createElement("tr");
      cell(tr, t.topic); cell(tr, t.type);
      cell(tr, fmt(t.rate_hz, 1), "num"); cell(tr, fmt(t.max_gap_ms, 0), "num");
      const dm = cell(tr, t.deadline_misses === null ? "–" : String(t.deadline_misses), "num");
      if (t.deadline_misses > 0) dm.classList.add("bad");
      const rj = cell(tr, t.rejected === null ? "–" : String(t.rejected), "num");
      if (t.rejected > 0) rj.classList.add("bad");
      cell(tr, t.writers_lost === null ? "–" : String(t.writers_lost), "num");
      tbody.appendChild(tr);
    }
    body.dataset.meshes = String(Number(body.dataset.meshes) + 1);
  }
  function drawScene(s) {
    scene = s;
    for (const d of s.drones) {
      if (!d.p) continue;
      grow(d.p);
      if (!trails.has(d.name)) trails.set(d.name, []);
      const t = trails.get(d.name);
      t.push(d.p);
      if (t.length > TRAIL) t.shift();
    }
    drawViews();
    drawDrones();
    drawAlarms();
    document.getElementById("clock").textContent = "t = " + fmt(s.t_s, 1) + " s";
    if (views[0].s) document.getElementById("scale").textContent = "grid: 1 m";
    body.dataset.scenes = String(Number(body.dataset.scenes) + 1);
    body.dataset.drones = s.drones.map((d) => d.name).join(",");
    body.dataset.stamp = String(s.stamp_s);
    body.dataset.t = String(s.t_s);
  }

  // ---- the connection: reconnects after a second when it drops -------------------------------
  function connect() {
    const status = document.getElementById("connection");
    const ws = new WebSocket((location.protocol === "https:" ? "wss://" : "ws://") + location.host + "/ws");
    ws.onopen = () => { status.textContent = "live"; status.className = "ok"; };
    ws.onclose = () => { status.textContent = "disconnected, retrying"; status.className = "bad"; setTimeout(connect, 1000); };
    ws.onmessage = (ev) => {
      const m = JSON.parse(ev.data);
      if (m.kind === "scene") drawScene(m); else if (m.kind === "mesh") drawMesh(m);
    };
  }
  window.addEventListener("resize", drawViews);
  connect();
})();
