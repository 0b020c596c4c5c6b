// New analysis: the form sent as multipart with an upload bar; then to the job's page.
"use strict";
(function () {
  const form = document.getElementById("new-analysis");
  const bar = document.getElementById("upload-progress");
  const err = document.getElementById("form-error");
  const params = new URLSearchParams(location.search);
  if (params.get("athlete")) form.athlete.value = params.get("athlete");
  if (params.get("style")) form.style.value = params.get("style");
  form.addEventListener("submit", (ev) => {
    ev.preventDefault();
    sl.showError(err, "");
    const data = new FormData(form);
    const mode = data.get("camera_mode");
    data.delete("camera_mode");
    if (mode !== "upload") data.delete("camera");
    if (mode !== "saved") data.delete("camera_id");
    if (mode === "none") data.set("camera_name", "none");
    if (mode === "upload" && !form.camera.files.length) {
      sl.showError(err, "Choose the clip's calibration.toml, or pick a camera.");
      return;
    }
    const xhr = new XMLHttpRequest();
    xhr.open("POST", "/api/analyses");
    bar.hidden = false;
    document.getElementById("start").disabled = true;
    xhr.upload.onprogress = (e) => { if (e.lengthComputable) bar.value = e.loaded / e.total; };
    xhr.onload = () => {
      let body = {};
      try { body = JSON.parse(xhr.responseText); } catch (e) { body = {detail: xhr.responseText}; }
      if (xhr.status === 201) { location.href = "/analyses/" + body.id; return; }
      document.getElementById("start").disabled = false;
      bar.hidden = true;
      sl.showError(err, body.detail || `upload failed (${xhr.status})`);
    };
    xhr.onerror = () => {
      document.getElementById("start").disabled = false;
      sl.showError(err, "The upload did not reach the server; check the connection and try again.");
    };
    xhr.send(data);
  });
})();
