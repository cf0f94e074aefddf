#include "study/study_page_script.h"

namespace zsm {

std::string_view study_page_script() {
  return R"JS(// The perceptual study (zsm-pipeline study): start, training, the session's stimuli, export.
(function () {
  "use strict";
  var S = window.ZSM_STUDY;
  var app = document.getElementById("app");
  var params = new URLSearchParams(window.location.search);
  var state = { participant: params.get("participant") || "", session: parseInt(params.get("session") || "0", 10), answers: {} };
  var autofill = params.get("autofill") === "1";

  function el(tag, attrs, children) {
    var e = document.createElement(tag);
    Object.keys(attrs || {}).forEach(function (k) {
      if (k === "text") e.textContent = attrs[k];
      else if (k === "html") e.innerHTML = attrs[k];
      else e.setAttribute(k, attrs[k]);
    });
    (children || []).forEach(function (c) { e.appendChild(c); });
    return e;
  }
  function clear() { while (app.firstChild) app.removeChild(app.firstChild); window.scrollTo(0, 0); }
  function stimuli() { return S.sessions[state.session - 1] || []; }
  function button(text, onclick, id) {
    var b = el("button", { type: "button", text: text });
    if (id) b.id = id;
    b.addEventListener("click", onclick);
    return b;
  }

  function startPage() {
    clear();
    app.setAttribute("data-page", "start");
    var id = el("input", { id: "participant", type: "text", value: state.participant || "" });
    var select = el("select", { id: "session" });
    S.sessions.forEach(function (_, i) { select.appendChild(el("option", { value: String(i + 1), text: "Session " + (i + 1) })); });
    app.appendChild(el("h1", { text: S.title }));
    app.appendChild(el("p", { text: "Thank you for taking part. You will watch short stick-figure animations of people speaking and compare their gestures. Turn your sound on." }));
    app.appendChild(el("label", { text: "Your participant id: " }, [id]));
    app.appendChild(el("label", { text: " Session: " }, [select]));
    app.appendChild(el("p", {}, [button("Start", function () {
      state.participant = id.value.trim();
      if (!state.participant) { id.focus(); return; }
      state.session = parseInt(select.value, 10);
      trainingPage();
    }, "start")]));
  }

  function trainingPage() {
    clear();
    app.setAttribute("data-page", "training");
    app.appendChild(el("h1", { text: "Training: the 2-D skeleton" }));
    app.appendChild(el("p", { text: "The motion of a speaker in a video is captured by detecting the body in every frame and keeping a 2-D skeleton of joints: the neck, the shoulders, elbows and wrists of both arms, and the head (nose and eyes). In the same way, the upper-body movement of a virtual agent is shown as a 2-D skeleton of joints. Every animation in this study is such a stick figure, with the speech it gestures." }));
    if (S.training_svg) app.appendChild(el("figure", { html: S.training_svg + "<figcaption>The upper-body 2-D skeleton. Right and left are the figure's own: its right arm is on your left.</figcaption>" }));
    app.appendChild(el("p", { text: "Watch the arms: each arm gestures on its own (left, right, or both). The body orientation is the orientation of the shoulders and neck: a figure turned to one side shows its shoulders closer together and tilted. Gesture amplitude is how far the hands move away from the body; frequency is how often the figure gestures; velocity is how fast its hands move." }));
    if (S.training_video) app.appendChild(el("video", { src: S.training_video, controls: "", preload: "metadata", width: "480" }));
    app.appendChild(el("p", { text: "For every stimulus you will see three animations: Animation A, the Reference and Animation B. Answer six questions: does the Reference resemble A or B more, from 1 (very similar to A) to 5 (very similar to B)? Some stimuli show the same animation as A and B: then answer 3 (in between)." }));
    app.appendChild(el("p", {}, [button("Begin the session", function () { stimulusPage(0); }, "begin")]));
  }

  function stimulusPage(k) {
    var list = stimuli();
    if (k >= list.length) { exportPage(); return; }
    var st = list[k];
    clear();
    app.setAttribute("data-page", "stimulus");
    app.setAttribute("data-stimulus", st.id);
    app.appendChild(el("h2", { text: "Stimulus " + (k + 1) + " of " + list.length }));
    var row = el("div", { "class": "triplet" });
    [["Animation A", st.a], ["Reference", st.reference], ["Animation B", st.b]].forEach(function (v) {
      row.appendChild(el("figure", {}, [el("video", { src: v[1], controls: "", preload: "metadata", playsinline: "" }), el("figcaption", { text: v[0] })]));
    });
    app.appendChild(row);
    var play = button("Play all three", function () { row.querySelectorAll("video").forEach(function (v) { v.currentTime = 0; v.play(); }); });
    app.appendChild(el("p", {}, [play]));
    var form = el("form", { id: "questions" });
    var next = button(k + 1 < list.length ? "Next" : "Finish", function () {
      var a = {};
      var missing = S.factors.filter(function (f) {
        var c = form.querySelector("input[name=" + f.key + "]:checked");
        if (c) a[f.key] = parseInt(c.value, 10);
        return !c;
      });
      if (missing.length) { note.textContent = "Please answer every question (" + missing.length + " left)."; return; }
      state.answers[st.id] = a;
      stimulusPage(k + 1);
    }, "next");
    S.factors.forEach(function (f, q) {
      var fs = el("fieldset", { "class": "question", "data-factor": f.key });
      fs.appendChild(el("legend", { text: (q + 1) + ". " + f.name + ": " + f.question }));
      S.scale.forEach(function (label, i) {
        var input = el("input", { type: "radio", name: f.key, value: String(i + 1) });
        if (state.answers[st.id] && state.answers[st.id][f.key] === i + 1) input.checked = true;
        fs.appendChild(el("label", { "class": "choice" }, [input, document.createTextNode(" " + (i + 1) + ": " + label)]));
      });
      form.appendChild(fs);
    });
    app.appendChild(form);
    var note = el("p", { "class": "note" });
    app.appendChild(note);
    app.appendChild(el("p", {}, [next]));
  }

  function csv(v) { v = String(v); return /[",\n]/.test(v) ? '"' + v.replace(/"/g, '""') + '"' : v; }
  function exportText() {
    var lines = [["participant", "session", "stimulus"].concat(S.factors.map(function (f) { return f.key; })).join(",")];
    stimuli().forEach(function (st) {
      var a = state.answers[st.id];
      if (!a) return;
      lines.push([csv(state.participant), state.session, csv(st.id)].concat(S.factors.map(function (f) { return a[f.key] || ""; })).join(","));
    });
    return lines.join("\n") + "\n";
  }

  function exportPage() {
    clear();
    app.setAttribute("data-page", "export");
    var text = exportText();
    app.appendChild(el("h1", { text: "Thank you!" }));
    app.appendChild(el("p", { text: "Download your answers and send the file to the researchers." }));
    var name = "responses-" + state.participant.replace(/[^A-Za-z0-9_.-]/g, "_") + "-session" + state.session + ".csv";
    var link = el("a", { id: "download", download: name, text: "Download " + name });
    try { link.href = URL.createObjectURL(new Blob([text], { type: "text/csv" })); }
    catch (e) { link.href = "data:text/csv;charset=utf-8," + encodeURIComponent(text); }
    app.appendChild(el("p", {}, [link]));
    app.appendChild(el("pre", { id: "export", text: text }));
    document.body.setAttribute("data-done", "1");
  }

  function autofillAll() {
    if (!state.participant) state.participant = "autofill";
    if (!state.session) state.session = 1;
    stimuli().forEach(function (st, k) {
      var a = {};
      S.factors.forEach(function (f, q) { a[f.key] = st.a === st.b ? 3 : ((k + q) % 5) + 1; });
      state.answers[st.id] = a;
    });
    exportPage();
  }

  if (!S || !S.sessions || !S.sessions.length) { app.textContent = "stimuli.js is missing or holds no session."; return; }
  if (state.session && (state.session < 1 || state.session > S.sessions.length)) state.session = 0;
  if (autofill) autofillAll();
  else if (params.get("show") && state.session) stimulusPage(Math.max(0, parseInt(params.get("show"), 10) - 1));
  else if (state.participant && state.session) trainingPage();
  else startPage();
})();
)JS";
}

std::string_view study_page_style() {
  return R"CSS(body { font-family: sans-serif; margin: 1.5em auto; max-width: 1200px; padding: 0 1em; color: #222; }
.triplet { display: flex; gap: 1em; justify-content: center; }
.triplet figure { margin: 0; flex: 1; text-align: center; }
.triplet video { width: 100%; background: #000; }
figcaption { font-weight: bold; margin-top: 0.3em; }
fieldset.question { margin: 0.8em 0; border: 1px solid #ccc; }
label.choice { display: inline-block; margin: 0.2em 1em 0.2em 0; }
.note { color: #b00; }
svg.skeleton { display: block; margin: 0 auto; }
pre#export { background: #f4f4f4; padding: 0.5em; overflow: auto; }
button { font-size: 1.05em; padding: 0.4em 1.2em; }
)CSS";
}

}  // namespace zsm
