#!/usr/bin/env python3
"""The map page in a real browser (issue #17): headless Chromium driven by Selenium.

Starts csdb-server and router-server (--http-listen, loopback) on the Heidelberg data set, opens
the router's page in Debian's chromium through chromedriver, waits for the roads and stations,
clicks two points on the map, waits for the plan, and checks what the page drew against the
router's own answer to the same request over POST /v1/plan: one polyline per leg with the leg's
coordinates, one marker and one table row per stop with the same stations. Saves a screenshot
(map.png) under OUT_DIR. Prints "skipped:" and passes when chromium, chromedriver or selenium is
missing. usage: http_browser_test.py ROUTER_SERVER CSDB_SERVER DATASET WEB_DIR OUT_DIR
"""
import json
import os
import shutil
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from http_servers import TOKEN, call, start_both, work_dir  # noqa: E402

CHROMIUM = shutil.which('chromium')
CHROMEDRIVER = shutil.which('chromedriver') or ('/usr/bin/chromedriver' if os.path.exists('/usr/bin/chromedriver')
                                                else None)


def browser(user_data_dir):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for arg in ('--headless=new', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
                '--disable-component-update', '--disable-sync', '--no-first-run', '--no-proxy-server',
                '--disable-dev-shm-usage', '--window-size=1280,900', f'--user-data-dir={user_data_dir}'):
        options.add_argument(arg)
    return webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)


# The container pixels of the two stations farthest apart, from the page's own markers.
FARTHEST_STATIONS_ON_SCREEN = """
const pts = [];
map.eachLayer(l => { if (l instanceof L.CircleMarker && l.getTooltip()) pts.push(l.getLatLng()); });
if (pts.length < 2) return null;
let best = [pts[0], pts[1]], bestD = -1;
for (const a of pts) for (const b of pts) {
  const d = a.distanceTo(b);
  if (d > bestD) { bestD = d; best = [a, b]; }
}
return best.map(p => { const c = map.latLngToContainerPoint(p); return [c.x, c.y]; });
"""


def leg_coordinates(plan):
    """Every leg's GeoJSON coordinates as [[lat, lng], ...] rounded to 1e-6."""
    out = []
    for leg in plan.get('legs', []):
        coords = json.loads(leg['route']['geojson'])['geometry']['coordinates']
        out.append([[round(c[1], 6), round(c[0], 6)] for c in coords])
    return out


def occupy_a_station(csdb):
    """Reports every charge point of stations/1 charging for the next hour; returns its name."""
    name = 'stations/1'
    st, station, _ = call(csdb.base, 'GET', f'/v1/{name}')
    points = len(station.get('charge_points', [])) if st == 200 else 0
    now = time.time()
    report = {'station': name, 'charge_points': [{'charge_point': i, 'status': 'CHARGING',
                                                  'expected_end_time': now + 3600} for i in range(points)]}
    st, body, _ = call(csdb.base, 'POST', '/v1/status', report, headers={'Authorization': f'Bearer {TOKEN}'})
    if st != 200 or points == 0:
        raise RuntimeError(f'cannot occupy {name}: {st} {body}')
    return name


def run(driver, router, out_dir, busy):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import WebDriverWait

    failures = []

    def check(name, ok, detail=''):
        print(('ok   ' if ok else 'FAIL ') + name + ('' if ok else f': {detail}'))
        if not ok:
            failures.append(name)

    driver.get(router.base + '/')
    wait = WebDriverWait(driver, 120)
    wait.until(lambda d: d.find_element(By.ID, 'status').get_attribute('data-state') in ('ready', 'error'))
    status = driver.find_element(By.ID, 'status')
    check('page loads the data set', status.get_attribute('data-state') == 'ready', status.text)
    check('roads drawn (canvas)', len(driver.find_elements(By.CSS_SELECTOR, '#map canvas')) >= 1)
    # The CSDB's waits: the occupied station waits about an hour and is drawn red, the others not.
    waits = driver.execute_script('return window.evr.stationWaits')
    colours = driver.execute_script(
        'return Object.fromEntries(Object.entries(window.evr.stationMarkers).map(([n, m]) => [n, m.options.fillColor]))')
    check('waits from the CSDB', waits and waits.get(busy, {}).get('wait', 0) > 3000, waits.get(busy) if waits else None)
    check('the busy station is red', colours.get(busy) == '#d03020', colours.get(busy))
    others = [n for n in waits if n != busy]
    check('the others wait nothing', others and all(waits[n]['wait'] == 0 and waits[n]['in_service'] for n in others),
          {n: waits[n] for n in others if waits[n]['wait']})
    # A small battery, so that the trip across the data set needs a charging stop.
    for field, value in (('battery', '8'), ('soc', '0.3')):
        el = driver.find_element(By.ID, field)
        el.clear()
        el.send_keys(value)
    driver.find_element(By.CSS_SELECTOR, '#strategy option[value=STRATEGY_ADAPTIVE]').click()
    driver.find_element(By.ID, 'csdb').click()  # waits from the CSDB: the router asks csdb-server
    map_el = driver.find_element(By.ID, 'map')
    w, h = map_el.size['width'], map_el.size['height']
    # Two clicks a few pixels from the two stations farthest apart (so that both snap to the
    # network, which is sparse away from them); Selenium 4 offsets are from the element's centre.
    points = driver.execute_script(FARTHEST_STATIONS_ON_SCREEN)
    check('stations drawn', points is not None, 'fewer than two stations')
    if failures:
        return failures
    for x, y in points:
        ActionChains(driver).move_to_element_with_offset(map_el, int(x - w / 2) + 3, int(y - h / 2) + 3).click().perform()
    wait.until(lambda d: d.find_element(By.ID, 'status').get_attribute('data-state') in ('done', 'error'))
    check('plan drawn', status.get_attribute('data-state') == 'done', status.text)
    request = driver.execute_script('return window.evr.lastRequest')
    check('the page asked for a plan between its two clicks', request and 'location' in request['origin']
          and 'location' in request['destination'], request)
    check('with the page\'s battery, strategy and CSDB choice', request and request['vehicle']['battery_kwh'] == 8
          and request['strategy'] == 'STRATEGY_ADAPTIVE' and request['csdb']['enabled'], request)
    if failures:
        return failures
    st, plan, _ = call(router.base, 'POST', '/v1/plan', request)
    check('/v1/plan answers the page\'s request', st == 200, f'{st} {plan}')
    legs = leg_coordinates(plan)
    drawn = driver.execute_script(
        'return window.evr.legLayers.map(g => g.getLayers()[0].getLatLngs()'
        '.map(p => [Math.round(p.lat * 1e6) / 1e6, Math.round(p.lng * 1e6) / 1e6]))')
    check('one drawn polyline per leg', len(drawn) == len(legs) >= 1, f'{len(drawn)} vs {len(legs)}')
    close = all(len(d) == len(l) and all(abs(p[0] - q[0]) <= 2e-6 and abs(p[1] - q[1]) <= 2e-6 for p, q in zip(d, l))
                for d, l in zip(drawn, legs))
    check('drawn legs follow /v1/plan', close and len(drawn) == len(legs),
          f'{[len(d) for d in drawn]} vs {[len(l) for l in legs]} points; first {drawn[0][:3]} vs {legs[0][:3]}')
    check('leg paths in the SVG', len(driver.find_elements(By.CSS_SELECTOR, 'path.evr-leg')) == len(legs))
    stations = [s['station'] for s in plan.get('stops', [])]
    rows = [r.get_attribute('data-station') for r in driver.find_elements(By.CSS_SELECTOR, '#stops tr.evr-stop-row')]
    check('stop list equals /v1/plan', rows == stations, f'{rows} vs {stations}')
    check('a stop marker per stop', len(driver.find_elements(By.CSS_SELECTOR, 'path.evr-stop')) == len(stations))
    check('the trip needs a charging stop', len(stations) >= 1, 'no stops: the test would not check any')
    shot = os.path.join(out_dir, 'map.png')
    check('screenshot saved', driver.save_screenshot(shot) and os.path.getsize(shot) > 10_000, shot)
    print(f'screenshot: {shot}')
    return failures


def main():
    router_server, csdb_server, dataset, web_dir, out_dir = sys.argv[1:6]
    missing = [n for n, p in (('chromium', CHROMIUM), ('chromedriver', CHROMEDRIVER)) if not p]
    try:
        import selenium  # noqa: F401
    except ImportError:
        missing.append('python3-selenium')
    if missing:
        print(f'skipped: {", ".join(missing)} not installed (scripts/setup installs them)')
        return 0
    if not os.path.exists(dataset):
        print(f'skipped: {dataset} not prepared (the Heidelberg inputs are not under EVR_DATA_DIR)')
        return 0
    os.makedirs(out_dir, exist_ok=True)
    work = work_dir('evr_http_browser_')
    profile = tempfile.mkdtemp(prefix='evr_chromium_')
    router, csdb = start_both(router_server, csdb_server, dataset, work, web_dir=web_dir, map_csdb=True)
    driver = None
    try:
        driver = browser(profile)
        busy = occupy_a_station(csdb)
        failures = run(driver, router, out_dir, busy)
    finally:
        if driver:
            driver.quit()
        for s in (router, csdb):
            s.stop()
        shutil.rmtree(profile, ignore_errors=True)
    if failures:
        print(f'{len(failures)} failed; logs in {work}')
        return 1
    shutil.rmtree(work, ignore_errors=True)
    print('all passed')
    return 0


if __name__ == '__main__':
    sys.exit(main())
