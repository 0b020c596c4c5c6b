// Live swimmer: start a simulation, then to its page.
"use strict";
(function () {
  const form = document.getElementById("live-form");
  const err = form.querySelector(".error");
  form.addEventListener("submit", async (ev) => {
    ev.preventDefault();
    sl.showError(err, "");
    const d = new FormData(form);
    const body = {style: d.get("style"), camera: d.get("camera"),
                  cycle_s: d.get("cycle_s") ? parseFloat(d.get("cycle_s")) : null,
                  breathing: d.get("breathing") || null, fluid: d.get("fluid") || null};
    try {
      const s = await sl.api("POST", "/api/simulations", body);
      location.href = "/simulations/" + s.id;
    } catch (e) { sl.showError(err, e.message); }
  });
})();
