// The key-pose editor: the posed swimmer in side view, drag a limb, sliders within the joint
// limits, shares of the cycle; every change checked by the server (the style file's rules).
"use strict";
(function () {
  const canvas = document.getElementById("pose-canvas");
  const err = document.getElementById("editor-error");
  const baseSel = document.getElementById("base");
  const state = {base: baseSel.value, pose: 0, targets: {}, shares: null, data: null, drag: null};
  const SCALE = () => canvas.height / 2.8;  // px per metre
  const origin = () => [canvas.width / 2, canvas.height * 0.5];
  const toPx = ([x, z]) => [origin()[0] + x * SCALE(), origin()[1] - z * SCALE()];
  const toM = ([u, v]) => [(u - origin()[0]) / SCALE(), (origin()[1] - v) / SCALE()];

  async function refresh() {
    try {
      const d = await sl.api("POST", "/api/editor/preview", payload());
      show(d);
    } catch (e) { sl.showError(err, e.message); }
  }
  function payload(extra) {
    return Object.assign({base: state.base, pose: state.pose, targets: state.targets,
                          shares: state.shares}, extra || {});
  }
  function show(d) {
    sl.showError(err, "");
    state.data = d;
    if (!state.shares) state.shares = d.shares.slice();
    poses(); joints(); shares(); draw();
  }
  function poses() {
    const box = document.getElementById("poses");
    box.innerHTML = "";
    state.data.key_poses.forEach((p, i) => {
      const b = document.createElement("button");
      b.textContent = `${i + 1}. ${p.phase}`;
      b.className = i === state.pose ? "active" : "";
      b.addEventListener("click", () => { state.pose = i; refresh(); });
      box.appendChild(b);
    });
    document.getElementById("pose-name").textContent =
      `Joints of key-pose ${state.pose + 1} (${state.data.key_poses[state.pose].phase})`;
  }
  function joints() {
    const body = document.querySelector("#joints tbody");
    body.innerHTML = "";
    const t = state.data.key_poses[state.pose].targets;
    Object.keys(t).sort().forEach((name) => {
      const lim = state.data.limits[name] || [-180, 180];
      const tr = document.createElement("tr");
      tr.innerHTML = `<td>${name.replace(/_/g, " ")}</td><td><input type="range" min="${lim[0]}" max="${lim[1]}" step="1" value="${t[name]}" data-joint="${name}"></td><td class="v">${Math.round(t[name])}°</td>`;
      const input = tr.querySelector("input");
      input.addEventListener("input", () => { tr.querySelector(".v").textContent = `${input.value}°`; });
      input.addEventListener("change", () => {
        (state.targets[state.pose] = state.targets[state.pose] || {})[name] = parseFloat(input.value);
        refresh();
      });
      body.appendChild(tr);
    });
  }
  function shares() {
    const box = document.getElementById("shares");
    box.innerHTML = "";
    state.data.key_poses.forEach((p, i) => {
      const l = document.createElement("label");
      l.innerHTML = `${i + 1}. ${p.phase}<input type="number" min="1" max="80" step="0.5" value="${(state.shares[i] * 100).toFixed(1)}">`;
      l.querySelector("input").addEventListener("change", (e) => {
        state.shares[i] = Math.max(0.01, parseFloat(e.target.value) / 100);
        const total = state.shares.reduce((a, b) => a + b, 0);
        state.shares = state.shares.map((s) => s / total);  // they make the whole cycle
        refresh();
      });
      box.appendChild(l);
    });
  }
  function draw() {
    const r = canvas.getBoundingClientRect();
    if (canvas.width !== Math.round(r.width)) canvas.width = Math.round(r.width);
    const ctx = canvas.getContext("2d");
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    const v = state.data.view;
    const pts = Object.assign({}, v.points);
    if (state.drag) pts[state.drag.name] = state.drag.at;
    const order = v.bones.slice().sort((a, b) => (a[0][0] === "l" ? 1 : 0) - (b[0][0] === "l" ? 1 : 0));
    order.forEach(([a, b]) => {
      const left = a.startsWith("l_") || b.startsWith("l_");
      const right = a.startsWith("r_") || b.startsWith("r_");
      ctx.strokeStyle = left ? "#e8590c" : right ? "#adb5bd" : "#495057";
      ctx.lineWidth = left ? 7 : 6; ctx.lineCap = "round";
      const [x0, y0] = toPx(pts[a]), [x1, y1] = toPx(pts[b]);
      ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); ctx.stroke();
    });
    const [hx, hy] = toPx(pts.head);
    ctx.fillStyle = "#495057"; ctx.beginPath(); ctx.arc(hx, hy, 13, 0, 2 * Math.PI); ctx.fill();
    handles().forEach((n) => {
      const [x, y] = toPx(pts[n]);
      ctx.fillStyle = "#fff"; ctx.strokeStyle = "#e8590c"; ctx.lineWidth = 3;
      ctx.beginPath(); ctx.arc(x, y, 9, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
    });
  }
  function handles() {
    return state.data.draggable.filter((n) => !n.startsWith("r_") || !state.data.alternate)
      .filter((n) => !n.startsWith("r_"));
  }
  function hit(e) {
    const r = canvas.getBoundingClientRect();
    const u = (e.clientX - r.left) * canvas.width / r.width, v = (e.clientY - r.top) * canvas.height / r.height;
    let best = null, bestD = 22;
    handles().forEach((n) => {
      const [x, y] = toPx(state.data.view.points[n]);
      const d = Math.hypot(x - u, y - v);
      if (d < bestD) { best = n; bestD = d; }
    });
    return [best, [u, v]];
  }
  canvas.addEventListener("pointerdown", (e) => {
    if (!state.data) return;
    const [name] = hit(e);
    if (!name) return;
    canvas.setPointerCapture(e.pointerId);
    state.drag = {name, at: state.data.view.points[name]};
  });
  canvas.addEventListener("pointermove", (e) => {
    if (!state.drag) return;
    const [, uv] = hit(e);
    state.drag.at = toM(uv);
    draw();
  });
  canvas.addEventListener("pointerup", async () => {
    if (!state.drag) return;
    const {name, at} = state.drag;
    state.drag = null;
    try {
      const d = await sl.api("POST", "/api/editor/drag", payload({keypoint: name, to: at}));
      state.targets = d.targets;
      show(d);
    } catch (e) { sl.showError(err, e.message); draw(); }
  });
  baseSel.addEventListener("change", () => {
    state.base = baseSel.value; state.pose = 0; state.targets = {}; state.shares = null; refresh();
  });
  document.getElementById("save").addEventListener("click", async () => {
    const f = document.getElementById("save-form");
    try {
      const s = await sl.api("POST", "/api/library/styles", payload({
        name: f.name.value, athlete: f.athlete.value}));
      document.getElementById("saved").hidden = false;
      document.getElementById("saved").dataset.id = s.id;
      document.getElementById("analyse-with").href = `/new?style=${s.id}` + (s.athlete ? `&athlete=${encodeURIComponent(s.athlete)}` : "");
    } catch (e) { sl.showError(err, e.message); }
  });
  document.getElementById("swim-live").addEventListener("click", async (e) => {
    e.preventDefault();
    try {
      const s = await sl.api("POST", "/api/simulations", {style: document.getElementById("saved").dataset.id, camera: "deck"});
      location.href = "/simulations/" + s.id;
    } catch (ex) { sl.showError(err, ex.message); }
  });
  window.addEventListener("resize", () => state.data && draw());
  refresh();
})();
