// Models and cameras: upload forms.
"use strict";
document.querySelectorAll("form[data-api]").forEach((form) => {
  const err = form.querySelector(".error");
  form.addEventListener("submit", async (ev) => {
    ev.preventDefault();
    sl.showError(err, "");
    try {
      await sl.api("POST", form.dataset.api, new FormData(form));
      location.reload();
    } catch (e) { sl.showError(err, e.message); }
  });
});
