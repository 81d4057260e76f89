// tools/report.py's page script, inlined into every report.html (no network, no library).
//
// The page's data is the JSON in <script id="trc-data">: images {ID: {label, hdr | ldr}} and sequences
// {NAME: {frames: [numbers], images: [IDs]}}. An HDR image is base64 of zlib-deflated bytes: uint16 width,
// uint16 height (little-endian), then width*height*3 float16 linear RGB, row by row from the top. It is
// tone-mapped here as trc's PNG previews are (2^exposure, clamp to [0, 1], sRGB transfer, 8 bits), at the
// exposure the header's control sets. An LDR image is an <img data-image=ID> of the page (a PNG data URI).
//
// A "source" names what a canvas shows: an image ID, or "seq:NAME", the current frame of a sequence.
// canvas.view[data-src] shows a source; .wipe blocks show source A left of the slider and B right of it;
// .zoom blocks show a square region of several sources enlarged; the scrubber sets the current frame.
// window.TRC exposes the decoded images and the state (the browser test reads them).
"use strict";
(function () {
  const DATA = JSON.parse(document.getElementById("trc-data").textContent);
  const IMAGES = {};
  const state = { exposure: 0, frameIndex: 0, playing: null };
  window.TRC = { DATA, IMAGES, state, ready: false };

  const HALF = new Float32Array(65536);
  for (let h = 0; h < 65536; h++) {
    const s = h & 0x8000 ? -1 : 1, e = (h >> 10) & 31, m = h & 1023;
    HALF[h] = e === 0 ? s * m * Math.pow(2, -24) : e === 31 ? (m ? NaN : s * Infinity) : s * (1 + m / 1024) * Math.pow(2, e - 15);
  }

  function bytesOf(b64) {
    const bin = atob(b64), out = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
    return out;
  }

  async function inflate(bytes) {
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("deflate"));
    return new Uint8Array(await new Response(stream).arrayBuffer());
  }

  async function decodeHdr(id, spec) {
    const raw = await inflate(bytesOf(spec.hdr));
    const dv = new DataView(raw.buffer, raw.byteOffset, raw.byteLength);
    const w = dv.getUint16(0, true), h = dv.getUint16(2, true), n = w * h * 3;
    if (w === 0 || h === 0 || raw.length !== 4 + 2 * n)
      throw new Error(`image ${id}: ${raw.length} bytes do not hold ${w}x${h} RGB half floats`);
    const rgb = new Float32Array(n);
    for (let i = 0; i < n; i++) rgb[i] = HALF[dv.getUint16(4 + 2 * i, true)];
    return { w, h, rgb, label: spec.label };
  }

  async function decodeLdr(id, spec) {
    const img = document.querySelector(`img[data-image="${id}"]`);
    if (!img) throw new Error(`image ${id}: no <img> in the page`);
    await img.decode();
    const c = document.createElement("canvas");
    c.width = img.naturalWidth;
    c.height = img.naturalHeight;
    const g = c.getContext("2d");
    g.drawImage(img, 0, 0);
    return { w: c.width, h: c.height, ldr: g.getImageData(0, 0, c.width, c.height).data, label: spec.label };
  }

  function srgb(v) {
    if (!(v > 0)) return 0;
    v = Math.min(v, 1);
    return v <= 0.0031308 ? 12.92 * v : 1.055 * Math.pow(v, 1 / 2.4) - 0.055;
  }

  // RGBA bytes of an image at the current exposure (LDR images ignore it).
  function pixels(id) {
    const im = IMAGES[id];
    if (!im) throw new Error(`no image ${id}`);
    if (im.ldr) return im.ldr;
    if (im.cacheExposure === state.exposure) return im.cache;
    const s = Math.pow(2, state.exposure), n = im.w * im.h, out = new Uint8ClampedArray(4 * n);
    for (let p = 0; p < n; p++) {
      for (let c = 0; c < 3; c++) out[4 * p + c] = Math.round(255 * srgb(s * im.rgb[3 * p + c]));
      out[4 * p + 3] = 255;
    }
    im.cache = out;
    im.cacheExposure = state.exposure;
    return out;
  }

  function resolve(src) {
    if (src.startsWith("seq:")) {
      const seq = DATA.sequences[src.slice(4)];
      if (!seq) throw new Error(`no sequence ${src}`);
      return seq.images[Math.min(state.frameIndex, seq.images.length - 1)];
    }
    return src;
  }

  function sizeCanvas(canvas, w, h) {
    if (canvas.width !== w) canvas.width = w;
    if (canvas.height !== h) canvas.height = h;
    const k = Number(canvas.dataset.scale || 1);
    canvas.style.width = `${w * k}px`;
    canvas.style.height = `${h * k}px`;
  }

  function drawView(canvas) {
    const id = resolve(canvas.dataset.src), im = IMAGES[id];
    sizeCanvas(canvas, im.w, im.h);
    canvas.getContext("2d").putImageData(new ImageData(new Uint8ClampedArray(pixels(id)), im.w, im.h), 0, 0);
    canvas.dataset.shown = id;
    if (canvas.dataset.src.startsWith("seq:")) canvas.dataset.frame = String(currentFrame(canvas.dataset.src.slice(4)));
  }

  function currentFrame(name) {
    const seq = DATA.sequences[name];
    return seq.frames[Math.min(state.frameIndex, seq.frames.length - 1)];
  }

  function drawWipe(block) {
    const a = resolve(block.querySelector("select.wipe-a").value), b = resolve(block.querySelector("select.wipe-b").value);
    const ia = IMAGES[a], ib = IMAGES[b];
    if (ia.w !== ib.w || ia.h !== ib.h) throw new Error(`slider: ${a} is ${ia.w}x${ia.h} but ${b} is ${ib.w}x${ib.h}`);
    const pos = block.querySelector("input.wipe-pos");
    const split = Math.round(Number(pos.value) / Number(pos.max) * ia.w);
    const pa = pixels(a), pb = pixels(b), out = new Uint8ClampedArray(4 * ia.w * ia.h);
    for (let y = 0; y < ia.h; y++)
      for (let x = 0; x < ia.w; x++) {
        const i = 4 * (y * ia.w + x), src = x < split ? pa : pb;
        out[i] = src[i]; out[i + 1] = src[i + 1]; out[i + 2] = src[i + 2]; out[i + 3] = 255;
      }
    const canvas = block.querySelector("canvas.wipe-canvas");
    sizeCanvas(canvas, ia.w, ia.h);
    canvas.getContext("2d").putImageData(new ImageData(out, ia.w, ia.h), 0, 0);
    canvas.dataset.split = String(split);
    canvas.dataset.shownA = a;
    canvas.dataset.shownB = b;
    const line = block.querySelector(".wipe-line");
    if (line) line.style.left = `${split * Number(canvas.dataset.scale || 1)}px`;
    block.querySelector(".wipe-label").textContent = `${IMAGES[a].label} | ${IMAGES[b].label} at column ${split} of ${ia.w}`;
  }

  function drawZoom(block) {
    const size = Number(block.querySelector("select.zoom-size").value);
    const cx = Number(block.querySelector("input.zoom-x").value), cy = Number(block.querySelector("input.zoom-y").value);
    const out = 192;
    for (const canvas of block.querySelectorAll("canvas.zoom")) {
      const id = resolve(canvas.dataset.src), im = IMAGES[id];
      const x0 = Math.max(0, Math.min(im.w - size, Math.round(cx - size / 2)));
      const y0 = Math.max(0, Math.min(im.h - size, Math.round(cy - size / 2)));
      const tmp = document.createElement("canvas");
      tmp.width = im.w;
      tmp.height = im.h;
      tmp.getContext("2d").putImageData(new ImageData(new Uint8ClampedArray(pixels(id)), im.w, im.h), 0, 0);
      canvas.width = out;
      canvas.height = out;
      const g = canvas.getContext("2d");
      g.imageSmoothingEnabled = false;
      g.fillStyle = "#000";
      g.fillRect(0, 0, out, out);
      const sw = Math.min(size, im.w), sh = Math.min(size, im.h);
      g.drawImage(tmp, x0, y0, sw, sh, 0, 0, out * sw / size, out * sh / size);
      canvas.dataset.region = `${x0},${y0},${sw},${sh}`;
    }
    block.querySelector(".zoom-label").textContent = `region ${size}x${size} px around (${cx}, ${cy}); click an image to move it`;
  }

  function drawFrameWidgets() {
    for (const s of document.querySelectorAll("input.scrubber")) {
      const seq = DATA.sequences[s.dataset.seq];
      if (Number(s.value) !== state.frameIndex) s.value = String(state.frameIndex);
      const label = document.querySelector(`.frame-label[data-seq="${s.dataset.seq}"]`);
      if (label) label.textContent = `frame ${seq.frames[state.frameIndex]} (${state.frameIndex + 1} of ${seq.frames.length})`;
    }
    for (const m of document.querySelectorAll("line.frame-marker")) {
      const xs = m.dataset.xs.split(" ").map(Number), x = xs[Math.min(state.frameIndex, xs.length - 1)];
      m.setAttribute("x1", x);
      m.setAttribute("x2", x);
    }
    for (const tr of document.querySelectorAll("tr[data-frame-index]"))
      tr.classList.toggle("current", Number(tr.dataset.frameIndex) === state.frameIndex);
  }

  function drawAll() {
    for (const c of document.querySelectorAll("canvas.view")) drawView(c);
    for (const b of document.querySelectorAll(".wipe")) drawWipe(b);
    for (const b of document.querySelectorAll(".zoom-block")) drawZoom(b);
    drawFrameWidgets();
    const ev = document.getElementById("exposure-value");
    if (ev) ev.textContent = `${state.exposure >= 0 ? "+" : ""}${state.exposure.toFixed(2)} stops`;
  }

  function guarded(fn) {
    return function (...args) {
      try {
        return fn.apply(this, args);
      } catch (e) {
        fail(e);
      }
    };
  }

  function fail(e) {
    console.error(`report: ${e && e.message ? e.message : e}`);
    document.body.dataset.error = String(e && e.message ? e.message : e);
    const box = document.getElementById("page-error");
    if (box) box.textContent = `This report could not be shown: ${document.body.dataset.error}`;
  }

  function setFrame(i) {
    state.frameIndex = i;
    drawAll();
  }

  function wire() {
    const exp = document.getElementById("exposure");
    if (exp) {
      exp.addEventListener("input", guarded(() => { state.exposure = Number(exp.value); drawAll(); }));
      document.getElementById("exposure-reset").addEventListener("click", guarded(() => {
        exp.value = "0"; state.exposure = 0; drawAll();
      }));
    }
    for (const b of document.querySelectorAll(".wipe"))
      for (const el of b.querySelectorAll("select, input"))
        el.addEventListener("input", guarded(() => drawWipe(b)));
    for (const b of document.querySelectorAll(".zoom-block"))
      for (const el of b.querySelectorAll("select, input"))
        el.addEventListener("input", guarded(() => drawZoom(b)));
    const zoomBlock = document.querySelector(".zoom-block");
    if (zoomBlock)
      for (const c of document.querySelectorAll("canvas.view, canvas.wipe-canvas"))
        c.addEventListener("click", guarded((ev) => {
          const r = c.getBoundingClientRect();
          zoomBlock.querySelector("input.zoom-x").value = String(Math.floor((ev.clientX - r.left) / r.width * c.width));
          zoomBlock.querySelector("input.zoom-y").value = String(Math.floor((ev.clientY - r.top) / r.height * c.height));
          drawZoom(zoomBlock);
        }));
    for (const s of document.querySelectorAll("input.scrubber"))
      s.addEventListener("input", guarded(() => setFrame(Number(s.value))));
    for (const btn of document.querySelectorAll("button.play")) {
      const seq = DATA.sequences[btn.dataset.seq];
      btn.addEventListener("click", guarded(() => {
        if (state.playing) {
          clearInterval(state.playing);
          state.playing = null;
          btn.textContent = "play";
          return;
        }
        const fps = Number(document.querySelector(`select.fps[data-seq="${btn.dataset.seq}"]`).value);
        btn.textContent = "pause";
        state.playing = setInterval(guarded(() => setFrame((state.frameIndex + 1) % seq.frames.length)), 1000 / fps);
      }));
    }
  }

  async function main() {
    for (const [id, spec] of Object.entries(DATA.images))
      IMAGES[id] = spec.hdr !== undefined ? await decodeHdr(id, spec) : await decodeLdr(id, spec);
    wire();
    drawAll();
    window.TRC.ready = true;
    document.body.dataset.ready = "1";
  }

  main().catch(fail);
})();
