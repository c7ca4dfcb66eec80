// The page of `loopdyn view` (view_scene.hpp: view_page): three.js from Debian's libjs-three inlined,
// the scene as JSON, and the script that builds and animates it.

#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "chart_page.hpp"
#include "loopdyn/model/errors.hpp"
#include "loopdyn/model/markup.hpp"
#include "view_scene.hpp"

namespace loopdyn::cli {

namespace fs = std::filesystem;

namespace {

/// A JavaScript file of libjs-three, made safe to inline in a <script> element.
std::string three_file(const std::string& dir, const std::string& rel) {
  const fs::path p = fs::path(dir) / rel;
  std::ifstream in(p, std::ios::binary);
  if (!in)
    throw InputError(fmt::format("error: {} not found: loopdyn view inlines three.js from Debian's package "
                                 "libjs-three (apt-get install libjs-three), or set LOOPDYN_THREE_DIR to a "
                                 "directory with three.min.js and examples/js/ of three.js r111",
                                 p.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return inline_script(ss.str());
}

const char* kStyle = R"CSS(
html, body { margin: 0; height: 100%; font: 13px/1.35 system-ui, sans-serif; color: #212529; background: #f4f5f7; }
#view { position: absolute; top: 0; bottom: 0; left: 320px; right: 0; }
@media (max-width: 700px) { #view { left: 0; } #panel { opacity: 0.85; } }
#view canvas { display: block; }
.labels { position: absolute; top: 0; left: 0; pointer-events: none; }
.label { font: 11px system-ui, sans-serif; color: #212529; background: rgba(255,255,255,0.75); padding: 0 3px; border-radius: 3px; white-space: nowrap; }
.label.cut { color: #c92a2a; font-weight: 600; }
.label.frame { color: #1864ab; }
.label.mass { color: #495057; font-style: italic; }
#panel { position: absolute; top: 10px; left: 10px; width: 300px; max-height: calc(100% - 20px); overflow: auto;
  background: rgba(255,255,255,0.93); border: 1px solid #ced4da; border-radius: 6px; padding: 10px 12px; box-sizing: border-box; }
#panel h1 { font-size: 15px; margin: 0 0 4px; }
#panel p { margin: 4px 0; }
#panel .small { color: #495057; font-size: 12px; }
#controls { display: flex; align-items: center; gap: 6px; margin: 8px 0; }
#controls input[type=range] { flex: 1; }
#panel table { border-collapse: collapse; width: 100%; margin: 6px 0; font-variant-numeric: tabular-nums; }
#panel td { padding: 1px 4px; border-bottom: 1px solid #e9ecef; }
#panel td.v { text-align: right; }
#panel label { display: block; }
.swatch { display: inline-block; width: 10px; height: 10px; border-radius: 2px; margin-right: 4px; vertical-align: baseline; }
#error { position: absolute; bottom: 10px; left: 10px; right: 10px; background: #fff5f5; color: #c92a2a; border: 1px solid #ffa8a8; padding: 8px; }
)CSS";

const char* kScript = R"JS(
(function () {
  'use strict';
  const S = JSON.parse(document.getElementById('scene-data').textContent);
  const view = document.getElementById('view');
  const nf = S.frames.length, ns = S.t.length;
  const width = () => view.clientWidth || 800, height = () => view.clientHeight || 600;

  const renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(width(), height());
  view.appendChild(renderer.domElement);
  const labels = new THREE.CSS2DRenderer();
  labels.setSize(width(), height());
  labels.domElement.className = 'labels';
  view.appendChild(labels.domElement);

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf4f5f7);
  const camera = new THREE.PerspectiveCamera(35, width() / height(), S.size / 200, S.size * 200);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x777788, 0.85));
  const sun = new THREE.DirectionalLight(0xffffff, 0.55);
  sun.position.set(1, -2, 3);
  scene.add(sun);
  const grid = new THREE.GridHelper(2 * S.size, 20, 0xadb5bd, 0xdee2e6);
  grid.rotation.x = Math.PI / 2;
  scene.add(grid);

  const loopColor = [0xe8590c, 0x7048e8, 0x0c8599, 0xc2255c, 0x2f9e44, 0x1971c2];
  const css = c => '#' + c.toString(16).padStart(6, '0');
  const neutral = 0x8d99ab;
  const r = S.size * 0.011;  // link radius
  const material = c => new THREE.MeshPhongMaterial({color: c, shininess: 40});
  const label = (text, cls) => {
    const d = document.createElement('div');
    d.className = 'label ' + (cls || '');
    d.textContent = text;
    return new THREE.CSS2DObject(d);
  };

  // one group per frame, placed by its pose at the current sample
  const frames = [];
  for (let j = 0; j < nf; ++j) {
    const g = new THREE.Group();
    g.matrixAutoUpdate = false;
    scene.add(g);
    frames.push(g);
  }
  const groups = {axes: [], jointLabels: [], masses: []};
  let meshes = 0;

  // links: cylinders between points fixed in frames, placed at every sample
  const cylinder = new THREE.CylinderBufferGeometry(1, 1, 1, 20);
  const links = S.segments.map(s => {
    const color = s.loop >= 0 ? loopColor[s.loop % loopColor.length] : neutral;
    const m = new THREE.Mesh(cylinder, material(color));
    m.userData = {seg: s, color: color, radius: s.slide ? 0.6 * r : r};
    scene.add(m);
    ++meshes;
    return m;
  });

  // joint axes (cylinders for revolute joints, boxes for prismatic), attached to their frames
  const jointGeometry = new THREE.CylinderBufferGeometry(2.1 * r, 2.1 * r, 6 * r, 24);
  jointGeometry.rotateX(Math.PI / 2);
  const slideGeometry = new THREE.BoxBufferGeometry(3.2 * r, 3.2 * r, 7 * r);
  const jointMeshes = S.joints.map(q => {
    const color = q.active ? 0xc92a2a : (q.loop >= 0 ? loopColor[q.loop % loopColor.length] : 0x495057);
    const m = new THREE.Mesh(q.prismatic ? slideGeometry : jointGeometry, material(q.active ? color : 0xf8f9fa));
    if (!q.active) {
      const edge = new THREE.LineSegments(new THREE.EdgesGeometry(m.geometry, 30), new THREE.LineBasicMaterial({color: color}));
      m.add(edge);
    }
    m.userData = {joint: q, color: color};
    frames[q.frame].add(m);
    ++meshes;
    const l = label(q.var + (q.active ? ' (active)' : ''));
    l.position.set(0, 0, 3.6 * r);
    frames[q.frame].add(l);
    groups.jointLabels.push(l);
    return m;
  });

  // the cuts: a ring at the closing frame, and the frame it must coincide with
  S.loops.forEach((loop, i) => {
    const ring = new THREE.Mesh(new THREE.TorusBufferGeometry(3.4 * r, 0.55 * r, 12, 40), material(0xe03131));
    frames[loop.closing].add(ring);
    ++meshes;
    const l = label('cut: ' + loop.closing + ' \u2261 ' + loop.target, 'cut');
    l.position.set(0, 0, -3.6 * r);
    frames[loop.closing].add(l);
  });

  // centres of mass (sphere volume in proportion to the mass) and the payload
  const heaviest = Math.max(1e-9, ...S.masses.map(m => m.mass), S.payload ? S.payload.mass : 0);
  const sphere = new THREE.SphereBufferGeometry(1, 20, 14);
  const addMass = (m, color, geometry, text) => {
    const size = 3.2 * r * Math.cbrt(Math.max(m.mass / heaviest, 0.05));
    const mesh = new THREE.Mesh(geometry, material(color));
    mesh.scale.set(size, size, size);
    mesh.position.set(m.at[1], m.at[2], m.at[3]);
    frames[m.at[0]].add(mesh);
    ++meshes;
    const l = label(text, 'mass');
    l.position.set(m.at[1], m.at[2], m.at[3]);
    frames[m.at[0]].add(l);
    groups.masses.push(mesh, l);
  };
  S.masses.forEach(m => addMass(m, 0x343a40, sphere, m.name + ' ' + m.mass.toPrecision(3) + ' kg'));
  if (S.payload) addMass(S.payload, 0x1971c2, new THREE.BoxBufferGeometry(1.6, 1.6, 1.6), S.payload.name + ' ' + S.payload.mass.toPrecision(3) + ' kg');

  // frames: axis triads (x red, y green, z blue) with their numbers, on demand
  for (let j = 0; j < nf; ++j) {
    const a = new THREE.AxesHelper(S.size * 0.07);
    const l = label(S.frames[j], 'frame');
    l.position.set(S.size * 0.02, S.size * 0.02, 0);
    a.add(l);
    a.visible = false;
    frames[j].add(a);
    groups.axes.push(a);
  }

  const pose = (k, f) => S.poses[k][f];
  const point = (k, p) => {
    const P = pose(k, p[0]), x = p[1], y = p[2], z = p[3];
    return new THREE.Vector3(P[0] * x + P[1] * y + P[2] * z + P[9], P[3] * x + P[4] * y + P[5] * z + P[10],
                             P[6] * x + P[7] * y + P[8] * z + P[11]);
  };
  const up = new THREE.Vector3(0, 1, 0);
  const coordRows = S.coords.map((name, i) => {
    const tr = document.createElement('tr');
    tr.innerHTML = '<td></td><td class="v"></td>';
    tr.firstChild.textContent = name + (i < S.n_active ? '' : ' (passive)');
    document.getElementById('coords').appendChild(tr);
    return tr.lastChild;
  });
  let current = 0;
  function show(k) {
    current = k;
    for (let j = 0; j < nf; ++j) {
      const P = pose(k, j);
      frames[j].matrix.set(P[0], P[1], P[2], P[9], P[3], P[4], P[5], P[10], P[6], P[7], P[8], P[11], 0, 0, 0, 1);
      frames[j].matrixWorldNeedsUpdate = true;
    }
    links.forEach(m => {
      const a = point(k, m.userData.seg.a), b = point(k, m.userData.seg.b);
      const d = b.clone().sub(a), len = d.length();
      m.visible = len > 1e-6;
      if (!m.visible) return;
      m.position.copy(a).add(b).multiplyScalar(0.5);
      m.quaternion.setFromUnitVectors(up, d.divideScalar(len));
      m.scale.set(m.userData.radius, len, m.userData.radius);
    });
    S.q[k].forEach((v, i) => {
      coordRows[i].textContent = S.revolute[i] ? (v * 180 / Math.PI).toFixed(3) + '\u00b0' : v.toFixed(4) + ' m';
    });
    document.getElementById('time').textContent = 't = ' + S.t[k].toFixed(3) + ' s';
    document.getElementById('slider').value = k;
  }

  // camera on the bounding box of the whole motion
  const box = new THREE.Box3();
  for (let k = 0; k < ns; ++k)
    for (let j = 0; j < nf; ++j) box.expandByPoint(new THREE.Vector3(pose(k, j)[9], pose(k, j)[10], pose(k, j)[11]));
  const centre = box.getCenter(new THREE.Vector3());
  const radius = Math.max(box.getSize(new THREE.Vector3()).length() / 2, S.size / 4);
  camera.position.copy(centre).add(new THREE.Vector3(1.1, -1.6, 0.8).normalize().multiplyScalar(radius * 3.6));
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.update();

  // the panel: loops, toggles, playback
  const legend = document.getElementById('loops');
  S.loops.forEach((loop, i) => {
    const p = document.createElement('p');
    p.innerHTML = '<span class="swatch"></span>';
    p.firstChild.style.background = css(loopColor[i % loopColor.length]);
    p.appendChild(document.createTextNode('loop ' + loop.index + ' (' + loop.kind + '): frame ' + loop.closing +
                                          ' closes frame ' + loop.target));
    legend.appendChild(p);
  });
  if (!S.loops.length) legend.textContent = 'no closed loops';
  const toggle = (id, on) => document.getElementById(id).addEventListener('change', e => on(e.target.checked));
  toggle('show-joint-labels', v => groups.jointLabels.forEach(l => { l.visible = v; }));
  toggle('show-masses', v => groups.masses.forEach(m => { m.visible = v; }));
  toggle('show-loops', v => {
    links.forEach(m => m.material.color.setHex(v ? m.userData.color : neutral));
  });
  // CSS2DRenderer shows a label by its own visibility, not its parent's
  const showFrames = v => groups.axes.forEach(a => { a.visible = v; a.children[0].visible = v; });
  showFrames(false);
  toggle('show-frames', showFrames);

  const slider = document.getElementById('slider'), play = document.getElementById('play');
  slider.max = ns - 1;
  let playing = false, startWall = 0, startT = 0;
  slider.addEventListener('input', () => { playing = false; play.textContent = '\u25b6 play'; show(+slider.value); });
  play.disabled = ns < 2;
  play.addEventListener('click', () => {
    playing = !playing;
    play.textContent = playing ? '\u275a\u275a pause' : '\u25b6 play';
    if (playing) {
      if (current >= ns - 1) current = 0;
      startWall = performance.now();
      startT = S.t[current];
    }
  });
  function tick(now) {
    if (playing && ns > 1) {
      let t = startT + (now - startWall) / 1000;
      if (t > S.t[ns - 1]) { startWall = now; startT = S.t[0]; t = S.t[0]; }
      let k = current;
      while (k < ns - 1 && S.t[k + 1] <= t) ++k;
      if (S.t[k] > t) k = 0;
      if (k !== current) show(k);
    }
    controls.update();
    renderer.render(scene, camera);
    labels.render(scene, camera);
    requestAnimationFrame(tick);
  }
  window.addEventListener('resize', () => {
    camera.aspect = width() / height();
    camera.updateProjectionMatrix();
    renderer.setSize(width(), height());
    labels.setSize(width(), height());
  });

  // the page's own check of the data it shows: every loop's closing frame on its target frame
  let closure = 0;
  for (let k = 0; k < ns; ++k)
    S.loops.forEach(loop => {
      const a = pose(k, loop.closing), b = pose(k, loop.target);
      for (let i = 0; i < 12; ++i) closure = Math.max(closure, Math.abs(a[i] - b[i]));
    });
  show(0);
  renderer.render(scene, camera);
  labels.render(scene, camera);
  document.getElementById('check').textContent = S.loops.length ?
      'largest closure gap over the motion (pose entries): ' + closure.toExponential(1) : '';
  document.body.dataset.samples = ns;
  document.body.dataset.meshes = meshes;
  document.body.dataset.closure = closure;
  document.body.dataset.ready = '1';
  requestAnimationFrame(tick);
})();
)JS";

}  // namespace

std::string view_page(const Scene& sc, const std::string& three_dir, const std::string& marker) {
  const std::string three = three_file(three_dir, "three.min.js");
  const std::string orbit = three_file(three_dir, "examples/js/controls/OrbitControls.js");
  const std::string css2d = three_file(three_dir, "examples/js/renderers/CSS2DRenderer.js");
  std::string warnings;
  for (const std::string& w : sc.warnings) warnings += "<p class=\"small\">warning: " + xml_escaped(w) + "</p>\n";
  std::ostringstream o;
  o << "<!DOCTYPE html><!-- " << marker << " -->\n"
    << "<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width\">\n"
    << "<title>" << xml_escaped(sc.robot) << " (loopdyn view)</title>\n<style>" << kStyle << "</style>\n"
    << "<script>window.addEventListener('error', function (e) { var d = document.getElementById('error'); "
       "if (d) { d.hidden = false; d.textContent = 'error: ' + e.message; } });</script>\n"
    << "</head>\n<body>\n<div id=\"view\"></div>\n<div id=\"panel\">\n<h1>" << xml_escaped(sc.robot) << "</h1>\n"
    << "<p class=\"small\">" << xml_escaped(sc.file) << "<br>" << xml_escaped(sc.motion) << "</p>\n"
    << "<div id=\"controls\"><button id=\"play\">\u25b6 play</button><input id=\"slider\" type=\"range\" min=\"0\" "
       "max=\"0\" value=\"0\"><span id=\"time\"></span></div>\n"
    << "<table id=\"coords\"></table>\n"
    << "<label><input id=\"show-loops\" type=\"checkbox\" checked> loops in colour</label>\n"
    << "<label><input id=\"show-joint-labels\" type=\"checkbox\" checked> joint names</label>\n"
    << "<label><input id=\"show-masses\" type=\"checkbox\" checked> centres of mass, payload</label>\n"
    << "<label><input id=\"show-frames\" type=\"checkbox\"> frames (x red, y green, z blue)</label>\n"
    << "<div id=\"loops\"></div>\n"
    << "<p class=\"small\">Red cylinders: active joints; white: passive joints; red rings: the cuts, where a "
       "loop's virtual frame must coincide with its target frame. Spheres: centres of mass (volume in proportion "
       "to the mass); blue box: the payload. Drag to rotate, right-drag to pan, wheel to zoom.</p>\n"
    << "<p class=\"small\" id=\"check\"></p>\n"
    << warnings << "</div>\n<div id=\"error\" hidden></div>\n"
    << "<script>\n"
    << three << "\n</script>\n<script>\n"
    << orbit << "\n</script>\n<script>\n"
    << css2d << "\n</script>\n<script type=\"application/json\" id=\"scene-data\">" << scene_json(sc)
    << "</script>\n<script>" << kScript << "</script>\n</body>\n</html>\n";
  return o.str();
}

}  // namespace loopdyn::cli
