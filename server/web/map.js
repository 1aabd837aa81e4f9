// evroute's map page: the data set's roads as the base layer (GET /v1/network, simplified for
// the zoom), its stations as markers (GET /v1/dataset) coloured by power or, when the router
// names the CSDB's HTTP API (GET /v1/map-config), by the CSDB's wait now (POST /v1/waits there),
// and a plan between two clicked points (POST /v1/plan) drawn leg by leg with its stops. window.evr holds the last request and answer
// for the browser test, which compares them with its own /v1/plan call.
'use strict';

const evr = { lastRequest: null, lastResponse: null, legLayers: [], picks: [], stationMarkers: {}, stationWaits: {} };
window.evr = evr;

const map = L.map('map', { preferCanvas: false, zoomControl: true });
const canvas = L.canvas({ padding: 0.2 });
const roads = L.layerGroup().addTo(map);
const stations = L.layerGroup().addTo(map);
const plan = L.layerGroup().addTo(map);
const picks = L.layerGroup().addTo(map);
const legColours = ['#1f6fd1', '#d1491f'];

function setStatus(state, text) {
  const el = document.getElementById('status');
  el.dataset.state = state;
  el.textContent = text;
}

function minutes(s) { return `${Math.round(s / 60)} min`; }
function clock(epoch) { return new Date(epoch * 1000).toISOString().substring(11, 16) + ' UTC'; }

async function getJson(url, options) {
  const resp = await fetch(url, options);
  const body = await resp.json();
  if (!resp.ok) throw new Error(`${body.code || resp.status}: ${body.message || resp.statusText}`);
  return body;
}

// The roads for the current zoom, replaced whenever the zoom changes.
let roadsZoom = -1;
async function loadRoads() {
  const zoom = Math.max(0, Math.min(18, Math.round(map.getZoom())));
  if (zoom === roadsZoom) return;
  roadsZoom = zoom;
  const net = await getJson(`/v1/network?zoom=${zoom}`);
  if (zoom !== roadsZoom) return;  // a later zoom won the race
  const lines = [];
  for (let i = 0; i + 3 < net.lines.length; i += 4) {
    lines.push([[net.lines[i], net.lines[i + 1]], [net.lines[i + 2], net.lines[i + 3]]]);
  }
  roads.clearLayers();
  L.polyline(lines, { renderer: canvas, color: '#999', weight: 1, interactive: false }).addTo(roads);
}

function stationColour(kw) {
  if (kw >= 150) return '#0a7d32';
  if (kw >= 50) return '#48b36b';
  return '#a5d6b3';
}

async function loadDataset() {
  const info = await getJson('/v1/dataset?include_stations=true');
  document.getElementById('dataset').textContent =
      `${info.stations} stations, ${Math.round(info.total_length_km)} km of roads (${info.fingerprint})`;
  map.fitBounds([[info.bbox_min.lat, info.bbox_min.lng], [info.bbox_max.lat, info.bbox_max.lng]]);
  for (const s of info.station_list || []) {
    evr.stationMarkers[s.name] = L.circleMarker([s.location.lat, s.location.lng], {
      renderer: canvas, radius: 3, weight: 1, color: '#234', fillColor: stationColour(s.max_power_kw || 0),
      fillOpacity: 0.9,
    }).bindTooltip(`${s.name}: ${s.charge_points || 0} points, ${s.max_power_kw || 0} kW`).addTo(stations);
  }
  await loadRoads();
  const config = await getJson('/v1/map-config');
  if (config.csdb_url) {
    evr.csdbUrl = config.csdb_url;
    await loadWaits().catch((e) => {
      document.getElementById('dataset').textContent += ` (no waits from the CSDB: ${e.message})`;
    });
    setInterval(() => loadWaits().catch(() => {}), 60000);
  }
}

// Grey: no charge point in service; yellow: a wait under 10 min; red: longer.
function waitColour(estimate) {
  if (!estimate.in_service) return '#888';
  if ((estimate.wait || 0) >= 600) return '#d03020';
  return (estimate.wait || 0) > 0 ? '#f0c000' : null;
}

// The CSDB's wait at every station for an arrival now, in one call.
async function loadWaits() {
  const names = Object.keys(evr.stationMarkers);
  const now = Date.now() / 1000;
  const resp = await getJson(`${evr.csdbUrl}/v1/waits`, {
    method: 'POST', headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify({ queries: names.map((station) => ({ station, arrival_time: now })) }),
  });
  (resp.estimates || []).forEach((e, i) => {
    const marker = evr.stationMarkers[names[i]];
    evr.stationWaits[names[i]] = { wait: e.wait || 0, in_service: !!e.in_service };
    const colour = waitColour(e);
    if (colour) marker.setStyle({ fillColor: colour, radius: 5 });
    marker.setTooltipContent(`${marker.getTooltip().getContent().split(' | ')[0]} | ` +
                             (e.in_service ? `wait now ${minutes(e.wait || 0)}` : 'not in service'));
  });
}

// "49.4,8.7" or "stations/12" -> a Waypoint message; null if neither.
function waypoint(text) {
  text = text.trim();
  if (/^stations\/\d+$/.test(text)) return { station: text };
  const m = text.match(/^(-?\d+(?:\.\d+)?)\s*,\s*(-?\d+(?:\.\d+)?)$/);
  return m ? { location: { lat: Number(m[1]), lng: Number(m[2]) } } : null;
}

function planRequest(origin, destination) {
  return {
    origin, destination,
    vehicle: {
      battery_kwh: Number(document.getElementById('battery').value),
      initial_soc: Number(document.getElementById('soc').value),
    },
    strategy: document.getElementById('strategy').value,
    csdb: { enabled: document.getElementById('csdb').checked, fallback_to_zero_waits: true },
    geometry: { geojson: true },
    departure_time: Math.floor(Date.now() / 1000),
  };
}

function drawPlan(resp) {
  plan.clearLayers();
  evr.legLayers = [];
  (resp.legs || []).forEach((leg, i) => {
    const layer = L.geoJSON(JSON.parse(leg.route.geojson), {
      style: { color: legColours[i % 2], weight: 5, opacity: 0.85, className: 'evr-leg' },
    }).bindTooltip(`leg ${i + 1}: ${(leg.route.length_m / 1000).toFixed(1)} km, ` +
                   `SOC ${(leg.soc_start || 0).toFixed(2)} → ${(leg.soc_end || 0).toFixed(2)}`);
    layer.addTo(plan);
    evr.legLayers.push(layer);
  });
  const rows = document.querySelector('#stops tbody');
  rows.innerHTML = '';
  (resp.stops || []).forEach((stop) => {
    L.circleMarker([stop.location.lat, stop.location.lng], {
      radius: 7, color: '#000', weight: 2, fillColor: '#ffd000', fillOpacity: 1, className: 'evr-stop',
    }).bindTooltip(`${stop.station}: ${minutes(stop.charge_s || 0)} charging`).addTo(plan);
    const tr = document.createElement('tr');
    tr.className = 'evr-stop-row';
    tr.dataset.station = stop.station;
    const cells = [stop.station, clock(stop.arrival_time), minutes(stop.expected_wait_s || 0),
                   minutes(stop.charge_s || 0), `${(stop.soc_in || 0).toFixed(2)} → ${(stop.soc_out || 0).toFixed(2)}`];
    for (const c of cells) tr.appendChild(Object.assign(document.createElement('td'), { textContent: c }));
    rows.appendChild(tr);
  });
  const t = resp.totals;
  document.getElementById('totals').textContent =
      `${(t.length_m / 1000).toFixed(1)} km, ${minutes(t.total_s)} in all: ${minutes(t.driving_s || 0)} driving, ` +
      `${minutes(t.waiting_s || 0)} waiting, ${minutes(t.charging_s || 0)} charging; ${(resp.stops || []).length} stops`;
}

async function runPlan(origin, destination) {
  const req = planRequest(origin, destination);
  evr.lastRequest = req;
  setStatus('planning', 'planning…');
  try {
    const resp = await getJson('/v1/plan', {
      method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(req),
    });
    evr.lastResponse = resp;
    drawPlan(resp);
    setStatus('done', `plan (${resp.strategy})`);
  } catch (e) {
    plan.clearLayers();
    setStatus('error', e.message);
  }
}

map.on('click', (e) => {
  if (evr.picks.length === 2) {
    evr.picks = [];
    picks.clearLayers();
  }
  const p = { lat: Number(e.latlng.lat.toFixed(6)), lng: Number(e.latlng.lng.toFixed(6)) };
  evr.picks.push(p);
  L.circleMarker([p.lat, p.lng], { radius: 6, color: evr.picks.length === 1 ? '#080' : '#800', weight: 3 })
      .addTo(picks);
  document.getElementById(evr.picks.length === 1 ? 'from' : 'to').value = `${p.lat},${p.lng}`;
  if (evr.picks.length === 2) runPlan({ location: evr.picks[0] }, { location: evr.picks[1] });
});

document.getElementById('options').addEventListener('submit', (e) => {
  e.preventDefault();
  const from = waypoint(document.getElementById('from').value);
  const to = waypoint(document.getElementById('to').value);
  if (!from || !to) {
    setStatus('error', 'From and To must be "lat,lng" or "stations/N"');
    return;
  }
  runPlan(from, to);
});

map.on('zoomend', () => { loadRoads().catch((e) => setStatus('error', e.message)); });
loadDataset().then(() => setStatus('ready', 'click two points to plan'))
    .catch((e) => setStatus('error', e.message));
