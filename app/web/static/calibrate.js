// Calibrating a camera: the board video uploaded (then its job's progress over SSE), a frame
// of the footage, pool landmarks clicked on it (pick which landmark each click is; undo), the
// pose solved by the server and kept as a camera of the library.
"use strict";
(function () {
  const boardForm = document.getElementById("board-form");
  if (boardForm) {
    const bar = document.getElementById("upload-progress");
    const err = document.getElementById("form-error");
    boardForm.addEventListener("submit", (ev) => {
      ev.preventDefault();
      sl.showError(err, "");
      const xhr = new XMLHttpRequest();
      xhr.open("POST", "/api/calibrations");
      bar.hidden = false;
      document.getElementById("board-start").disabled = true;
      xhr.upload.onprogress = (e) => { if (e.lengthComputable) bar.value = e.loaded / e.total; };
      xhr.onload = () => {
        let body = {};
        try { body = JSON.parse(xhr.responseText); } catch (e) { body = {detail: xhr.responseText}; }
        if (xhr.status === 201) { location.href = "/calibrations/" + body.id; return; }
        document.getElementById("board-start").disabled = false;
        bar.hidden = true;
        sl.showError(err, body.detail || `upload failed (${xhr.status})`);
      };
      xhr.onerror = () => {
        document.getElementById("board-start").disabled = false;
        sl.showError(err, "The upload did not reach the server; check the connection and try again.");
      };
      xhr.send(new FormData(boardForm));
    });
    return;
  }

  const root = document.getElementById("calibration");
  const id = root.dataset.id;
  const status = document.getElementById("cal-status");
  const img = document.getElementById("frame");
  const svg = document.getElementById("clicks");
  const poolSel = document.getElementById("pool");
  const markSel = document.getElementById("landmark");
  const tbody = document.querySelector("#click-list tbody");
  const solveBtn = document.getElementById("solve");
  const poseErr = document.getElementById("pose-error");
  const result = document.getElementById("pose-result");
  let pools = {};
  let clicks = [];   // [{landmark, pixel: [u, v]}] in the frame's pixels
  let pose = null;   // the last solved pose (errors, reprojected pixels)
  let lensDone = root.dataset.status === "done";
  // the frame's own size (px): the clicks are in its pixels, whatever size it is shown at
  let W = parseFloat(img.getAttribute("width")) || 1, H = parseFloat(img.getAttribute("height")) || 1;

  // --- the lens' job ---------------------------------------------------------------------
  function showJob(s) {
    status.textContent = s.status;
    status.className = "status " + s.status;
    document.getElementById("cal-progress").value = s.progress || 0;
    document.getElementById("cal-stage").textContent =
      s.status === "running" ? `${s.stage || ""} ${Math.round((s.progress || 0) * 100)}%` : "";
    sl.showError(document.getElementById("cal-error"), s.error || "");
  }
  if (!["done", "failed", "cancelled"].includes(root.dataset.status)) {
    const es = new EventSource(`/api/calibrations/${id}/events`);
    es.addEventListener("progress", (e) => showJob(JSON.parse(e.data)));
    es.addEventListener("end", async (e) => {
      es.close();
      showJob(JSON.parse(e.data));
      const c = await sl.api("GET", `/api/calibrations/${id}`);
      if (c.intrinsics) {
        const i = c.intrinsics;
        document.getElementById("intrinsics").textContent =
          `RMS ${i.rms_px.toFixed(2)} px over ${i.views_used} views of the board (found in ` +
          `${i.frames_with_board} of ${i.frames_examined} frames); ${i.size[0]}x${i.size[1]} px, ` +
          `focal length ${i.fx.toFixed(1)} px`;
        lensDone = true;
        update();
      }
    });
  }

  // --- the frame -------------------------------------------------------------------------
  document.getElementById("footage-form").addEventListener("submit", async (ev) => {
    ev.preventDefault();
    const err = document.getElementById("footage-error");
    sl.showError(err, "");
    document.getElementById("footage-start").disabled = true;
    try {
      const c = await sl.api("POST", `/api/calibrations/${id}/footage`, new FormData(ev.target));
      showFrame(c.frame);
      clicks = []; pose = null; result.textContent = "";
      update();
    } catch (e) { sl.showError(err, e.message); }
    document.getElementById("footage-start").disabled = false;
  });

  function showFrame(frame) {
    [W, H] = frame.size;
    img.setAttribute("width", W);
    img.setAttribute("height", H);
    img.src = `${frame.url}?t=${Date.now()}`;
    document.getElementById("calib").hidden = false;
    svg.setAttribute("viewBox", `0 0 ${frame.size[0]} ${frame.size[1]}`);
  }
  if (img.getAttribute("src")) svg.setAttribute("viewBox", `0 0 ${W} ${H}`);

  img.addEventListener("click", (e) => {
    const name = markSel.value;
    if (!name) return;
    const r = img.getBoundingClientRect();
    const u = (e.clientX - r.left) * W / r.width;
    const v = (e.clientY - r.top) * H / r.height;
    clicks = clicks.filter((c) => c.landmark !== name);
    clicks.push({landmark: name, pixel: [Math.round(u * 10) / 10, Math.round(v * 10) / 10]});
    pose = null;
    nextLandmark();
    update();
  });
  document.getElementById("undo").addEventListener("click", () => {
    const last = clicks.pop();
    if (last) markSel.value = last.landmark;
    pose = null;
    update();
  });

  // --- landmarks -------------------------------------------------------------------------
  function fillLandmarks() {
    const p = pools[poolSel.value];
    const groups = new Map();  // "lane3_t_start_left" -> "lane3": one group a lane, rope, wall
    p.landmarks.forEach((m) => {
      const g = m.name.split("_")[0];
      if (!groups.has(g)) groups.set(g, []);
      groups.get(g).push(`<option value="${m.name}">${m.name.replace(/_/g, " ")} ` +
        `(${m.pool_m.map((x) => x.toFixed(2)).join(", ")} m)</option>`);
    });
    markSel.innerHTML = Array.from(groups, ([g, opts]) =>
      `<optgroup label="${g}">${opts.join("")}</optgroup>`).join("");
    clicks = [];
    pose = null;
    update();
  }
  function nextLandmark() {
    const used = new Set(clicks.map((c) => c.landmark));
    const opts = Array.from(markSel.options);
    const start = Math.max(0, markSel.selectedIndex);
    for (let k = 1; k <= opts.length; k++) {
      const o = opts[(start + k) % opts.length];
      if (!used.has(o.value)) { markSel.value = o.value; return; }
    }
  }
  poolSel.addEventListener("change", fillLandmarks);

  function update() {
    const ns = "http://www.w3.org/2000/svg";
    svg.innerHTML = "";
    const r = 7 * W / Math.max(1, img.getBoundingClientRect().width || W);
    clicks.forEach((c, i) => {
      const [u, v] = c.pixel;
      const circle = document.createElementNS(ns, "circle");
      circle.setAttribute("cx", u); circle.setAttribute("cy", v); circle.setAttribute("r", r);
      svg.appendChild(circle);
      const t = document.createElementNS(ns, "text");
      t.setAttribute("x", u + r * 1.2); t.setAttribute("y", v - r * 0.8);
      t.setAttribute("font-size", 2.2 * r);
      t.textContent = String(i + 1);
      svg.appendChild(t);
      if (pose && pose.reprojected[c.landmark]) {
        const [x, y] = pose.reprojected[c.landmark];
        const path = document.createElementNS(ns, "path");
        path.setAttribute("class", "reproj");
        path.setAttribute("d", `M${x - r} ${y}H${x + r}M${x} ${y - r}V${y + r}`);
        svg.appendChild(path);
      }
    });
    tbody.innerHTML = clicks.map((c, i) => {
      const e = pose && pose.errors_px[c.landmark];
      return `<tr><td>${i + 1}</td><td>${c.landmark.replace(/_/g, " ")}</td>` +
        `<td>${c.pixel[0].toFixed(1)}, ${c.pixel[1].toFixed(1)}</td>` +
        `<td>${e === undefined || e === null ? "" : e.toFixed(1) + " px"}</td>` +
        `<td><button type="button" class="subtle" data-remove="${i}" title="remove">×</button></td></tr>`;
    }).join("") || `<tr><td colspan="5" class="empty">no landmark clicked yet</td></tr>`;
    solveBtn.disabled = !(lensDone && clicks.length >= 4);
    solveBtn.title = !lensDone ? "the lens is not calibrated yet" :
      clicks.length < 4 ? `click ${4 - clicks.length} more landmark(s)` : "";
  }
  tbody.addEventListener("click", (e) => {
    const i = e.target.dataset.remove;
    if (i === undefined) return;
    clicks.splice(parseInt(i, 10), 1);
    pose = null;
    update();
  });
  window.addEventListener("resize", update);

  solveBtn.addEventListener("click", async () => {
    sl.showError(poseErr, "");
    result.textContent = "";
    solveBtn.disabled = true;
    try {
      const c = await sl.api("POST", `/api/calibrations/${id}/pose`, {
        pool: poolSel.value, points: clicks, name: document.getElementById("camera-name").value});
      showPose(c);
      result.dataset.camera = c.camera.id;
    } catch (e) { sl.showError(poseErr, e.message); }
    update();
  });

  function showPose(c) {
    pose = c.pose;
    const [x, y, z] = pose.camera_position_m;
    const left = pose.landmarks_left_out.length ?
      ` Left out (they do not fit): ${pose.landmarks_left_out.join(", ")}.` : "";
    result.innerHTML = `<b>Kept as camera “${c.camera.name}”</b>: RMS ${pose.rms_px.toFixed(2)} px over ` +
      `${pose.landmarks_used} landmarks; the camera stands at x ${x.toFixed(2)} m, y ${y.toFixed(2)} m, ` +
      `${z.toFixed(2)} m above the water.${left} ` +
      `<a class="button" href="/new">Analyse a clip with it</a> <a class="button" href="/live">Swim live through it</a>`;
  }

  sl.api("GET", "/api/calibration/pools").then((list) => {
    list.forEach((p) => { pools[p.name] = p; });
    const saved = JSON.parse(root.dataset.pose || "null");
    if (saved && pools[saved.pool]) poolSel.value = saved.pool;
    fillLandmarks();
    if (saved) {  // the last pose solved: its clicks shown again
      clicks = saved.clicks.map((c) => ({landmark: c.landmark, pixel: c.pixel}));
      showPose({pose: saved, camera: {name: root.dataset.camera}});
      nextLandmark();
      update();
    }
    img.addEventListener("load", update);
  });
})();
