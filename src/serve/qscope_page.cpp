#include "serve/qscope_page.h"

namespace qscope::serve {

// Query parameters of the page: encoding=tight|tight-lossless|hextile|raw (what the server is
// asked to send; default tight-lossless, measured fastest in bench/bench_browser.mjs),
// reconnect=0 (no automatic reconnect).
const std::string& QscopePageHtml() {
  static const std::string kHtml = R"html(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>qscope</title>
<style>
  html, body { margin: 0; height: 100%; overflow: hidden; background: #dcdcdc;
               font: 14px/1.4 "DejaVu Sans", sans-serif; }
  body { display: flex; flex-direction: column; }
  #bar { flex: 0 0 auto; height: 24px; display: flex; align-items: center; gap: 10px;
         padding: 0 8px; background: #30343a; color: #eee; white-space: nowrap; }
  #bar button, #bar a { font: inherit; color: #eee; background: #4a5058; border: 0;
                        border-radius: 3px; padding: 1px 8px; cursor: pointer;
                        text-decoration: none; }
  #bar button:hover, #bar a:hover { background: #5d646e; }
  #state { flex: 1 1 auto; overflow: hidden; text-overflow: ellipsis; }
  #state.bad { color: #ffb0a0; }
  #screen { flex: 1 1 auto; position: relative; overflow: hidden; }
  .menu { position: absolute; top: 24px; z-index: 10; background: #30343a; color: #eee;
          padding: 8px 12px; border-radius: 0 0 4px 4px; display: none; }
  .menu.open { display: block; }
  .menu a { display: block; color: #cde; padding: 2px 0; }
  #save { right: 40px; } #help { right: 0; width: 420px; }
  #help table { border-collapse: collapse; } #help td { padding: 2px 8px 2px 0; vertical-align: top; }
  #help kbd { background: #4a5058; border-radius: 3px; padding: 0 4px; }
</style>
</head>
<body>
<div id="bar">
  <span id="state">connecting...</span>
  <button id="reconnect" type="button" hidden>reconnect</button>
  <button id="save_button" type="button" title="download the current view">save</button>
  <button id="help_button" type="button" title="keyboard and mouse">?</button>
</div>
<div id="save" class="menu"><div id="save_list">...</div></div>
<div id="help" class="menu">
<table>
<tr><td><kbd>&larr;</kbd> <kbd>&rarr;</kbd></td><td>previous / next iteration (no field active)</td></tr>
<tr><td>click a point</td><td>performance: pick that iteration; slice, magnifier: play that start</td></tr>
<tr><td>drag in a plot</td><td>pan</td></tr>
<tr><td>wheel in a plot</td><td>zoom about the pointer (over an axis: that axis only)</td></tr>
<tr><td>right-drag</td><td>box zoom</td></tr>
<tr><td>double-click</td><td>fit the plot to its data</td></tr>
<tr><td>drag the orange box</td><td>move the magnifier window (lower-right corner: resize)</td></tr>
<tr><td><kbd>Tab</kbd> <kbd>Enter</kbd></td><td>next field / accept a typed value</td></tr>
<tr><td><kbd>PgUp</kbd> <kbd>PgDn</kbd></td><td>scroll the panels when the window is too small for them</td></tr>
<tr><td><kbd>Esc</kbd></td><td>close this help</td></tr>
</table>
</div>
<div id="screen"></div>
<script type="module">
import RFB from './core/rfb.js';

const params = new URLSearchParams(location.search);
const stateEl = document.getElementById('state');
const reconnectButton = document.getElementById('reconnect');
const screenEl = document.getElementById('screen');
const root = document.documentElement;
let rfb = null;
let retry = null;

// What the server is asked to send, best first (RFB encoding numbers): the session's pictures
// are flat colours and text, for which lossless Tight (zlib) decodes fastest in noVNC.
const kEncodings = { raw: 0, copyrect: 1, rre: 2, hextile: 5, tight: 7, tightpng: -260 };
const encoding = params.get('encoding') || 'tight-lossless';
const clientEncodings = RFB.messages.clientEncodings;
RFB.messages.clientEncodings = (sock, encs) => {
  let chosen = encs;
  if (encoding === 'raw' || encoding === 'hextile') {
    chosen = [kEncodings[encoding], ...encs.filter((e) => e < -200 && e !== kEncodings.tightpng)];
  } else if (encoding === 'tight-lossless') {
    // no quality level: Tight never turns to JPEG
    chosen = encs.filter((e) => e !== kEncodings.tightpng && !(e >= -32 && e <= -23));
  }
  window.qscopeEncodings = chosen;
  return clientEncodings(sock, chosen);
};

function setState(text, bad) {
  stateEl.textContent = text;
  stateEl.classList.toggle('bad', !!bad);
}

function connect() {
  clearTimeout(retry);
  reconnectButton.hidden = true;
  root.classList.remove('qscope_connected', 'qscope_disconnected');
  setState('connecting...');
  const scheme = location.protocol === 'https:' ? 'wss' : 'ws';
  rfb = new RFB(screenEl, `${scheme}://${location.host}/websockify`, { shared: true });
  rfb.resizeSession = true;   // the session takes the window's size
  rfb.scaleViewport = false;
  rfb.clipViewport = false;
  rfb.focusOnClick = true;
  rfb.background = '#dcdcdc';
  window.qscopeRfb = rfb;
  rfb.addEventListener('connect', () => {
    root.classList.add('qscope_connected');
    setState('connected');
    rfb.focus();
  });
  rfb.addEventListener('securityfailure', (e) => {
    setState(`refused: ${e.detail.reason || 'security failure'}`, true);
  });
  rfb.addEventListener('credentialsrequired', () => {
    const password = window.prompt('VNC password of this session');
    if (password === null) rfb.disconnect(); else rfb.sendCredentials({ password });
  });
  rfb.addEventListener('disconnect', (e) => {
    root.classList.remove('qscope_connected');
    root.classList.add('qscope_disconnected');
    if (!stateEl.classList.contains('bad')) {
      setState(e.detail.clean ? 'disconnected' : 'connection lost', !e.detail.clean);
    }
    reconnectButton.hidden = false;
    if (params.get('reconnect') !== '0' && !e.detail.clean) retry = setTimeout(connect, 2000);
  });
}
reconnectButton.addEventListener('click', connect);

// menus: save (the current view's files) and help
function toggle(id, open) {
  const menu = document.getElementById(id);
  const now = open === undefined ? !menu.classList.contains('open') : open;
  menu.classList.toggle('open', now);
  return now;
}
async function fillSaveList() {
  const list = document.getElementById('save_list');
  list.textContent = 'listing...';
  try {
    const answer = await fetch('view/', { cache: 'no-store' });
    if (!answer.ok) throw new Error(`${answer.status}`);
    const files = (await answer.json()).files;
    list.textContent = '';
    for (const f of files) {
      const a = document.createElement('a');
      a.href = `view/${encodeURIComponent(f.name)}`;
      a.download = f.name;
      a.textContent = `${f.name} (${f.what})`;
      list.appendChild(a);
    }
  } catch (e) {
    list.textContent = `cannot list the view: ${e.message}`;
  }
}
document.getElementById('save_button').addEventListener('click', () => {
  toggle('help', false);
  if (toggle('save')) fillSaveList();
});
document.getElementById('help_button').addEventListener('click', () => {
  toggle('save', false);
  toggle('help');
});
document.addEventListener('keydown', (e) => {
  if (e.key === 'Escape') { toggle('help', false); toggle('save', false); }
}, true);
screenEl.addEventListener('mousedown', () => { toggle('help', false); toggle('save', false); }, true);

connect();
</script>
</body>
</html>
)html";
  return kHtml;
}

}  // namespace qscope::serve
