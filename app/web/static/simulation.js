// A live simulation: the MJPEG stream, a tap on the water sets the target, the state polled.
"use strict";
(function () {
  const root = document.getElementById("simulation");
  const id = root.dataset.id;
  const W = parseFloat(root.dataset.w), H = parseFloat(root.dataset.h);
  const img = document.getElementById("stream");
  const marker = document.getElementById("marker");
  const msg = document.getElementById("sim-message");
  const status = document.getElementById("sim-status");
  let running = true;
  let kept = false;
  img.src = `/api/simulations/${id}/stream`;

  img.addEventListener("click", async (e) => {
    const r = img.getBoundingClientRect();
    const u = (e.clientX - r.left) * W / r.width, v = (e.clientY - r.top) * H / r.height;
    try {
      await sl.api("POST", `/api/simulations/${id}/target`, {u, v});
      marker.style.left = `${(e.clientX - r.left)}px`;
      marker.style.top = `${(e.clientY - r.top)}px`;
      marker.hidden = false;
      msg.hidden = true;
    } catch (err) { msg.textContent = err.message; msg.hidden = false; }
  });

  const cycleInput = document.getElementById("cycle-input");
  const cycleAsked = document.getElementById("cycle-asked");
  document.getElementById("cycle-form").addEventListener("submit", async (e) => {
    e.preventDefault();
    try {
      const s = await sl.api("POST", `/api/simulations/${id}/cycle`, {cycle_s: parseFloat(cycleInput.value)});
      cycleAsked.textContent = `${s.cycle_asked_s.toFixed(2)} s from the next cycle`;
      msg.hidden = true;
    } catch (err) { msg.textContent = err.message; msg.hidden = false; }
  });

  async function stop(keep) {
    document.getElementById("stop").disabled = true;
    document.getElementById("discard").disabled = true;
    kept = keep;
    try { await sl.api("POST", `/api/simulations/${id}/stop`, {keep}); }
    catch (err) { msg.textContent = err.message; msg.hidden = false; }
    poll();
  }
  document.getElementById("stop").addEventListener("click", () => stop(true));
  document.getElementById("discard").addEventListener("click", () => stop(false));

  async function poll() {
    let s;
    try { s = await sl.api("GET", `/api/simulations/${id}`); } catch (err) { return; }
    status.textContent = s.status;
    status.className = "status " + s.status;
    const st = s.state || {};
    if (st.t_s !== undefined) {
      document.getElementById("t").textContent = st.t_s.toFixed(1);
      document.getElementById("speed").textContent = st.speed_mps.toFixed(2);
      document.getElementById("heading").textContent = st.heading_deg.toFixed(0);
      document.getElementById("phase").textContent = st.phase || "—";
      if (st.cycle_s !== undefined) {
        document.getElementById("cycle").textContent = st.cycle_s.toFixed(2);
        if (!cycleInput.value) cycleInput.value = st.cycle_s.toFixed(2);
        if (st.cycle_asked_s && Math.abs(st.cycle_asked_s - st.cycle_s) < 1e-6) cycleAsked.textContent = "";
      }
    }
    if (s.error) { msg.textContent = s.error; msg.hidden = false; }
    else if (st.stop_detail && s.status !== "running") { msg.textContent = st.stop_detail; msg.hidden = false; }
    const rep = s.report || {};
    if (rep.status) {
      document.getElementById("sim-report").hidden = false;
      document.getElementById("report-status").textContent = rep.status;
      document.getElementById("report-status").className = "status " + rep.status;
      document.getElementById("report-progress").value = rep.progress || 0;
      sl.showError(document.getElementById("report-error"), rep.error || "");
      if (rep.status === "done") {
        document.getElementById("report-links").innerHTML = s.files.map((n) =>
          `<a class="button" href="/api/simulations/${id}/files/${n}" target="_blank">${n}</a>`).join(" ");
      }
    }
    running = ["starting", "running", "ended"].includes(s.status) ||
              ["queued", "running"].includes(rep.status) || (kept && !rep.status);
    if (["stopped", "failed"].includes(s.status)) {
      document.getElementById("stop").disabled = true;
      document.getElementById("discard").disabled = true;
      document.querySelector("#cycle-form button").disabled = true;
    }
    if (running) setTimeout(poll, 500);
  }
  poll();
})();
