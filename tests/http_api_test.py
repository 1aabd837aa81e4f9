#!/usr/bin/env python3
"""HTTP/JSON API, OpenAPI description and /metrics of both servers (issue #17), end to end.

Starts csdb-server (with a bearer token) and router-server with --http-listen on loopback over the
Heidelberg data set and checks: /v1/plan answers the same plan as `evr-query plan --json` over
gRPC; /v1/pareto and /v1/dataset; every error status (400 malformed or misspelt body, 413 over
the size limit, 415 wrong content type, 404 unknown station and route, 401 without or with a
wrong token) with a {"code", "message"} body; the CSDB's waits, stations and token-guarded writes;
that docs/openapi.yaml and the served routes are the same set; that /metrics parses as the
Prometheus text format and counts the calls made; and that SIGTERM stops both servers cleanly.
usage: http_api_test.py ROUTER_SERVER CSDB_SERVER EVR_QUERY DATASET OPENAPI_YAML
"""
import json
import math
import os
import re
import shutil
import subprocess
import sys

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from http_servers import TOKEN, call, start_both, work_dir  # noqa: E402

DEPART = 1_700_000_000
failures = []
passes = 0


def check(name, ok, detail=''):
    global passes
    if ok:
        passes += 1
    else:
        failures.append(name)
        print(f'FAIL {name}: {detail}'[:2000])


def error_body(name, got, status, code):
    st, body, _ = got
    check(f'{name}: status {status}', st == status, f'got {st} {body}')
    check(f'{name}: JSON error', isinstance(body, dict) and body.get('code') == code and body.get('message'),
          f'got {body}')


def plan_request(a, b):
    return {'origin': {'station': a}, 'destination': {'station': b}, 'departure_time': DEPART,
            'vehicle': {'battery_kwh': 10, 'initial_soc': 0.3}, 'csdb': {'enabled': False,
                                                                         'fallback_to_zero_waits': True}}


def far_pair(info):
    """stations/0 and the station farthest from it."""
    st = info['station_list']
    p0 = st[0]['location']
    far = max(st, key=lambda s: math.hypot(s['location']['lat'] - p0['lat'], s['location']['lng'] - p0['lng']))
    return st[0]['name'], far['name']


def without_search_ms(plan):
    plan = json.loads(json.dumps(plan))
    plan.get('stats', {}).pop('search_ms', None)
    return plan


def check_router(router, query):
    st, info, _ = call(router.base, 'GET', '/v1/dataset?include_stations=true')
    check('dataset 200', st == 200 and info.get('stations', 0) > 1, f'{st} {str(info)[:300]}')
    if st != 200:
        return None
    check('dataset lists stations', len(info.get('station_list', [])) == info['stations'])
    a, b = far_pair(info)
    req = plan_request(a, b)
    st, plan, _ = call(router.base, 'POST', '/v1/plan', req)
    check('plan 200', st == 200 and plan.get('legs') and plan.get('totals'), f'{st} {str(plan)[:300]}')
    out = subprocess.run([query, '--router', f'127.0.0.1:{router.grpc_port}', 'plan', '--from', a, '--to', b,
                          '--battery', '10', '--soc', '0.3', '--depart', str(DEPART), '--no-csdb', '--json'],
                         capture_output=True, text=True)
    check('evr-query plan --json', out.returncode == 0, out.stderr)
    if out.returncode == 0 and st == 200:
        grpc_plan = json.loads(out.stdout)
        check('HTTP plan == gRPC plan', without_search_ms(plan) == without_search_ms(grpc_plan),
              f'\nHTTP {json.dumps(without_search_ms(plan))[:600]}\ngRPC {json.dumps(without_search_ms(grpc_plan))[:600]}')
    # curl's default content type (application/x-www-form-urlencoded) is read as JSON too.
    st, _, _ = call(router.base, 'POST', '/v1/plan', req, content_type='application/x-www-form-urlencoded')
    check('plan with curl -d content type', st == 200, st)
    st, pareto, _ = call(router.base, 'POST', '/v1/pareto', {'origin': {'station': a}, 'destination': {'station': b}})
    check('pareto 200', st == 200 and len(pareto.get('routes', [])) >= 1, f'{st} {str(pareto)[:300]}')
    st, reach, _ = call(router.base, 'POST', '/v1/range', {'origin': {'station': a},
                                                          'vehicle': {'battery_kwh': 10, 'initial_soc': 0.3}})
    check('range 200', st == 200 and int(reach.get('reachable_nodes', 0)) >= 1
          and '"Polygon"' in reach.get('outline_geojson', ''), f'{st} {str(reach)[:300]}')
    st, net, _ = call(router.base, 'GET', '/v1/network?zoom=12')
    check('network', st == 200 and len(net.get('lines', [])) >= 4 and len(net['lines']) % 4 == 0, st)
    st, coarse, _ = call(router.base, 'GET', '/v1/network?zoom=8')
    check('network simplified at low zoom', st == 200 and len(coarse['lines']) < len(net['lines']),
          f'{len(coarse.get("lines", []))} vs {len(net.get("lines", []))}')
    return info


def check_router_errors(router):
    base = router.base
    error_body('malformed JSON', call(base, 'POST', '/v1/plan', raw=b'{"origin": '), 400, 'INVALID_ARGUMENT')
    error_body('misspelt field', call(base, 'POST', '/v1/plan', {'orign': {}}), 400, 'INVALID_ARGUMENT')
    error_body('wrong type', call(base, 'POST', '/v1/plan', {'departure_time': 'soon'}), 400, 'INVALID_ARGUMENT')
    error_body('wrong content type', call(base, 'POST', '/v1/plan', {}, content_type='text/plain'), 415,
               'UNSUPPORTED_MEDIA_TYPE')
    error_body('oversize body', call(base, 'POST', '/v1/plan', raw=b' ' * (5 << 20)), 413, 'PAYLOAD_TOO_LARGE')
    # Chunked: no Content-Length to refuse up front, the server stops reading at its limit.
    error_body('oversize chunked body', call(base, 'POST', '/v1/plan', raw=iter([b' ' * (1 << 20)] * 5)), 413,
               'PAYLOAD_TOO_LARGE')
    # curl -d's form content type with a body over cpp-httplib's 8 KiB form limit is still read.
    padded = json.dumps(plan_request('stations/999999', 'stations/0')) + ' ' * 20000
    error_body('large form-typed body', call(base, 'POST', '/v1/plan', raw=padded.encode(),
                                             content_type='application/x-www-form-urlencoded'), 404, 'NOT_FOUND')
    error_body('non-UTF-8 body', call(base, 'POST', '/v1/plan', raw=b'\xff\xfe{"origin": 1}'), 400, 'INVALID_ARGUMENT')
    error_body('unknown station', call(base, 'POST', '/v1/plan', plan_request('stations/999999', 'stations/0')), 404,
               'NOT_FOUND')
    bad_battery = plan_request('stations/0', 'stations/1')
    bad_battery['vehicle'] = {'battery_kwh': 0}
    error_body('bad battery', call(base, 'POST', '/v1/plan', bad_battery), 400, 'INVALID_ARGUMENT')
    error_body('empty plan request', call(base, 'POST', '/v1/plan', raw=b''), 400, 'INVALID_ARGUMENT')
    error_body('unknown route', call(base, 'GET', '/v1/nothing'), 404, 'NOT_FOUND')
    error_body('GET of a POST route', call(base, 'GET', '/v1/plan'), 404, 'NOT_FOUND')
    st, body, _ = call(base, 'BREW', '/v1/plan')
    check('unknown HTTP method', st >= 400 and isinstance(body, dict) and body.get('code'), f'{st} {body}')
    error_body('bad zoom', call(base, 'GET', '/v1/network?zoom=x'), 400, 'INVALID_ARGUMENT')
    st, config, _ = call(base, 'GET', '/v1/map-config')
    check('map config without --map-csdb-url', st == 200 and config == {'csdb_url': ''}, f'{st} {config}')
    _, _, hdrs = call(base, 'GET', '/v1/dataset')
    check('no CORS on the router', 'Access-Control-Allow-Origin' not in hdrs, dict(hdrs))
    st, page, hdrs = call(base, 'GET', '/')
    check('map page', st == 200 and '/leaflet/leaflet.js' in page and 'text/html' in hdrs['Content-Type'], st)
    st, js, _ = call(base, 'GET', '/leaflet/leaflet.js')
    check('leaflet served', st == 200 and 'Leaflet' in js[:2000], st)


def check_csdb(csdb):
    base = csdb.base
    st, body, _ = call(base, 'POST', '/v1/waits', {'queries': [{'station': 'stations/0', 'arrival_time': DEPART},
                                                              {'station': 'stations/1', 'arrival_time': DEPART}],
                                                  'now': DEPART})
    check('waits 200', st == 200 and len(body.get('estimates', [])) == 2, f'{st} {body}')
    st, body, _ = call(base, 'GET', '/v1/stations/0')
    check('station 200', st == 200 and body.get('name') == 'stations/0' and len(body.get('hourly_utilization', [])) == 24,
          f'{st} {body}')
    check('station: 6 h forecast by default', len(body.get('forecast', [])) == 7, body.get('forecast'))
    st, body, _ = call(base, 'GET', '/v1/stations/0?forecast_hours=0')
    check('station: forecast_hours=0, no forecast', st == 200 and 'forecast' not in body, f'{st} {body}')
    error_body('forecast_hours too far', call(base, 'GET', '/v1/stations/0?forecast_hours=169'), 400,
               'INVALID_ARGUMENT')
    error_body('forecast_hours not a number', call(base, 'GET', '/v1/stations/0?forecast_hours=-1'), 400,
               'INVALID_ARGUMENT')
    error_body('unknown CSDB station', call(base, 'GET', '/v1/stations/99999999'), 404, 'NOT_FOUND')
    error_body('bad station id', call(base, 'GET', '/v1/stations/x'), 400, 'INVALID_ARGUMENT')
    stops = {'vehicle': 'car-1', 'trip': 't1', 'now': DEPART,
             'stops': [{'index': 0, 'station': 'stations/0', 'arrival_time': DEPART + 3600, 'charging_duration': 1800}]}
    error_body('write without token', call(base, 'POST', '/v1/stops:announce', stops), 401, 'UNAUTHENTICATED')
    error_body('write with a wrong token', call(base, 'POST', '/v1/stops:announce', stops,
                                                headers={'Authorization': 'Bearer nope'}), 401, 'UNAUTHENTICATED')
    auth = {'Authorization': f'Bearer {TOKEN}'}
    st, body, _ = call(base, 'POST', '/v1/stops:announce', stops, headers=auth)
    check('announce with the token', st == 200 and body.get('stored') == 1, f'{st} {body}')
    st, body, _ = call(base, 'GET', '/v1/vehicles/car-1/stops')
    check('stops listed', st == 200 and len(body.get('stops', [])) == 1, f'{st} {body}')
    st, body, _ = call(base, 'POST', '/v1/scenarios', {'scenario_id': 'http'}, headers=auth)
    check('create scenario', st == 200 and body.get('name') == 'scenarios/http', f'{st} {body}')
    error_body('create it again', call(base, 'POST', '/v1/scenarios', {'scenario_id': 'http'}, headers=auth), 409,
               'ALREADY_EXISTS')
    st, body, _ = call(base, 'GET', '/v1/scenarios/http')
    check('get scenario', st == 200 and body.get('name') == 'scenarios/http', f'{st} {body}')
    st, _, _ = call(base, 'POST', '/v1/scenarios/http:reset', {'keep_statistics': True}, headers=auth)
    check('reset scenario', st == 200, st)
    st, _, _ = call(base, 'DELETE', '/v1/scenarios/http', headers=auth)
    check('delete scenario', st == 200, st)
    error_body('deleted scenario', call(base, 'GET', '/v1/scenarios/http'), 404, 'NOT_FOUND')
    forecast_stops = check_forecast(base, auth)
    # CORS, for the router's map page: a preflight, and the header on answers.
    st, _, hdrs = call(base, 'OPTIONS', '/v1/waits', headers={'Origin': 'http://127.0.0.1:1',
                                                              'Access-Control-Request-Method': 'POST'})
    check('CORS preflight', st == 204 and hdrs.get('Access-Control-Allow-Origin') == '*'
          and 'Content-Type' in hdrs.get('Access-Control-Allow-Headers', ''), (st, dict(hdrs)))
    _, _, hdrs = call(base, 'GET', '/v1/stations/0')
    check('CORS header on answers', hdrs.get('Access-Control-Allow-Origin') == '*', dict(hdrs))
    return forecast_stops


def openapi_routes(path):
    """{server: {(METHOD, path)}} from docs/openapi.yaml's paths and x-evr-server."""
    doc = yaml.safe_load(open(path))
    out = {'router': set(), 'csdb': set()}
    for p, ops in doc['paths'].items():
        for method, op in ops.items():
            servers = op['x-evr-server']
            for s in servers if isinstance(servers, list) else [servers]:
                out[s].add((method.upper(), p))
    return doc, out


def example_url(doc, path, op):
    for param in op.get('parameters', []):
        if param.get('in') == 'path':
            path = path.replace('{' + param['name'] + '}', str(param['example']))
    return path


def check_openapi(router, csdb, openapi):
    doc, documented = openapi_routes(openapi)
    check('OpenAPI 3', str(doc.get('openapi', '')).startswith('3.'), doc.get('openapi'))
    for server in (router, csdb):
        served = server.routes()
        check(f'{server.name}: every served route is in openapi.yaml', served <= documented[server.name],
              sorted(served - documented[server.name]))
        check(f'{server.name}: every documented route is served', documented[server.name] <= served,
              sorted(documented[server.name] - served))
        for method, path in sorted(documented[server.name]):
            url = example_url(doc, path, doc['paths'][path][method.lower()])
            st, body, _ = call(server.base, method, url, {} if method == 'POST' else None)
            routed = not (st == 404 and isinstance(body, dict) and body.get('message', '').startswith('no route'))
            check(f'{server.name}: {method} {url} is routed', routed, f'{st} {body}')


METRIC_LINE = re.compile(r'^([a-zA-Z_:][a-zA-Z0-9_:]*)(\{(?:[a-zA-Z_][a-zA-Z0-9_]*="(?:[^"\\]|\\.)*",?)*\})? '
                         r'(-?[0-9.e+-]+|NaN|\+Inf|-Inf)( -?[0-9]+)?$')


def parse_metrics(text):
    """{(name, frozenset(labels)): value}; raises ValueError on a line that is not the text format."""
    out, types = {}, {}
    for n, line in enumerate(text.splitlines(), 1):
        if not line or line.startswith('# HELP '):
            continue
        if line.startswith('# TYPE '):
            _, _, name, kind = line.split(' ', 3)
            if kind not in ('counter', 'gauge', 'histogram', 'summary', 'untyped'):
                raise ValueError(f'line {n}: unknown type {kind}')
            types[name] = kind
            continue
        m = METRIC_LINE.match(line)
        if not m:
            raise ValueError(f'line {n}: {line!r}')
        labels = frozenset(re.findall(r'([a-zA-Z_][a-zA-Z0-9_]*)="((?:[^"\\]|\\.)*)"', m.group(2) or ''))
        base = re.sub(r'_(bucket|sum|count|total)$', '', m.group(1))
        if m.group(1) not in types and base not in types and base + '_total' not in types:
            raise ValueError(f'line {n}: {m.group(1)} has no TYPE')
        out[(m.group(1), labels)] = float(m.group(3))
    return out


def metric(metrics, name, **labels):
    want = set(labels.items())
    return sum(v for (n, ls), v in metrics.items() if n == name and want <= set(ls))


def check_forecast(base, auth):
    """GET /v1/stations/{id}'s forecast is EstimateWaits' answer at now + k h, and sees planned stops."""
    st, body, _ = call(base, 'POST', '/v1/scenarios', {'scenario_id': 'forecast'}, headers=auth)
    check('create forecast scenario', st == 200, f'{st} {body}')
    _, station, _ = call(base, 'GET', '/v1/stations/0?forecast_hours=0')
    points = len(station.get('charge_points', []))
    # Every charge point taken from now + 30 min to now + 2.5 h: arrivals at +1 h and +2 h wait.
    stops = {'scenario': 'scenarios/forecast', 'vehicle': 'fleet', 'trip': 'f', 'now': DEPART,
             'stops': [{'index': i, 'station': 'stations/0', 'arrival_time': DEPART + 1800, 'charging_duration': 7200}
                       for i in range(points)]}
    st, body, _ = call(base, 'POST', '/v1/stops:announce', stops, headers=auth)
    check('announce the forecast stops', st == 200 and body.get('stored') == points, f'{st} {body}')
    st, body, _ = call(base, 'GET', f'/v1/stations/0?scenario=scenarios/forecast&now={DEPART}&forecast_hours=4')
    forecast = body.get('forecast', [])
    check('forecast: now .. now + 4 h', st == 200 and [f.get('arrival_time') for f in forecast]
          == [DEPART + 3600 * k for k in range(5)], f'{st} {forecast}')
    check('forecast: planned stops seen', st == 200 and body.get('planned_stops') == points, body.get('planned_stops'))
    waits = [f.get('estimate', {}).get('wait', 0) for f in forecast]
    check('forecast: no wait now, waits at +1 h and +2 h, none at +3 h',
          len(waits) == 5 and waits[0] == 0 and waits[1] > 0 and waits[2] > 0 and waits[3] == 0, waits)
    st, est, _ = call(base, 'POST', '/v1/waits', {'scenario': 'scenarios/forecast', 'now': DEPART, 'queries': [
        {'station': 'stations/0', 'arrival_time': DEPART + 3600 * k} for k in range(5)]})
    check('forecast equals EstimateWaits', st == 200 and est.get('estimates') == [f.get('estimate') for f in forecast],
          f'{est} {forecast}')
    st, body, _ = call(base, 'GET', f'/v1/stations/0?scenario=scenarios/forecast&now={DEPART}&forecast_hours=1'
                       '&use_statistics=true')
    check('forecast with statistics', st == 200 and len(body.get('forecast', [])) == 2, f'{st} {body}')
    error_body('use_statistics not a bool', call(base, 'GET', '/v1/stations/0?use_statistics=maybe'), 400,
               'INVALID_ARGUMENT')
    return points


def check_metrics(router, csdb, info, forecast_stops):
    for server in (router, csdb):
        st, text, hdrs = call(server.base, 'GET', '/metrics')
        check(f'{server.name}: /metrics 200 text', st == 200 and 'text/plain' in hdrs['Content-Type'], st)
        try:
            m = parse_metrics(text)
        except ValueError as e:
            check(f'{server.name}: /metrics parses', False, e)
            continue
        check(f'{server.name}: in flight is this scrape', metric(m, 'evr_http_requests_in_flight') == 1,
              metric(m, 'evr_http_requests_in_flight'))
        check(f'{server.name}: 404s counted', metric(m, 'evr_http_requests_total', code='404') >= 1)
        check(f'{server.name}: no label value from a client\'s method', 'BREW' not in text)
        if server is router:
            plans = metric(m, 'evr_http_requests_total', method='POST', path='/v1/plan', code='200')
            check('router: plans counted', plans == 2, plans)
            hist = metric(m, 'evr_http_request_duration_seconds_count', method='POST', path='/v1/plan')
            all_plans = metric(m, 'evr_http_requests_total', method='POST', path='/v1/plan')
            check('router: latency histogram counts every plan', hist == all_plans and hist > 0, (hist, all_plans))
            inf = metric(m, 'evr_http_request_duration_seconds_bucket', method='POST', path='/v1/plan', le='+Inf')
            check('router: +Inf bucket holds every plan', inf == hist, (inf, hist))
            check('router: 400 counted', metric(m, 'evr_http_requests_total', path='/v1/plan', code='400') >= 3)
            check('router: 413 counted', metric(m, 'evr_http_requests_total', code='413') >= 1)
            check('router: data set info', metric(m, 'evr_dataset_info', fingerprint=info['fingerprint']) == 1)
            check('router: data set stations', metric(m, 'evr_dataset_stations') == info['stations'])
            # gRPC calls, HTTP's through the in-process channel and evr-query's over the network.
            grpc_plans = metric(m, 'evr_grpc_requests_total', method='PlanChargingRoute', code='OK')
            check('router: gRPC plans counted', grpc_plans == 3, grpc_plans)
            check('router: gRPC NOT_FOUND counted',
                  metric(m, 'evr_grpc_requests_total', method='PlanChargingRoute', code='NOT_FOUND') >= 1)
            check('router: gRPC latency histogram',
                  metric(m, 'evr_grpc_request_duration_seconds_count', method='PlanChargingRoute')
                  == metric(m, 'evr_grpc_requests_total', method='PlanChargingRoute'))
            check('router: search counters', metric(m, 'evr_router_search_expanded_total') > 0
                  and metric(m, 'evr_router_pareto_queries_total') >= 1, metric(m, 'evr_router_pareto_queries_total'))
        else:
            check('csdb: 401 counted', metric(m, 'evr_http_requests_total', path='/v1/stops:announce', code='401') >= 2)
            check('csdb: stations gauge', metric(m, 'evr_csdb_stations') == info['stations'],
                  metric(m, 'evr_csdb_stations'))
            check('csdb: scenarios gauge', metric(m, 'evr_csdb_scenarios') >= 1)
            check('csdb: gRPC writes refused counted',
                  metric(m, 'evr_grpc_requests_total', method='AnnounceStops', code='UNAUTHENTICATED') >= 2)
            check('csdb: gRPC writes counted', metric(m, 'evr_grpc_requests_total', method='AnnounceStops', code='OK') == 2)
            # car-1's stop (at DEPART + 1 h) expired when GET /v1/stations/0 ran on the wall clock.
            check('csdb: planned stops gauge, default scenario', metric(m, 'evr_csdb_planned_stops', scenario='default')
                  == 0 and 'evr_csdb_planned_stops{scenario="default"}' in text,
                  metric(m, 'evr_csdb_planned_stops', scenario='default'))
            check('csdb: planned stops gauge, forecast scenario',
                  metric(m, 'evr_csdb_planned_stops', scenario='forecast') == forecast_stops > 0,
                  (metric(m, 'evr_csdb_planned_stops', scenario='forecast'), forecast_stops))
            # Writes so far: the default scenario at the start, two announces, three scenario
            # writes (create, reset, delete of 'http') and the forecast scenario: 7 batches, fewer
            # transactions when group commit joined some.
            commits = metric(m, 'evr_csdb_store_commit_duration_seconds_count')
            check('csdb: store commit histogram', 1 <= commits <= 7
                  and metric(m, 'evr_csdb_store_commit_duration_seconds_sum') > 0
                  and metric(m, 'evr_csdb_store_commit_duration_seconds_bucket', le='+Inf') == commits, commits)
            check('csdb: committed writes', metric(m, 'evr_csdb_store_committed_writes_total') == 7,
                  metric(m, 'evr_csdb_store_committed_writes_total'))
            st, _, _ = call(server.base, 'DELETE', '/v1/scenarios/forecast', headers={'Authorization': f'Bearer {TOKEN}'})
            _, text, _ = call(server.base, 'GET', '/metrics')
            check('csdb: a deleted scenario leaves the planned stops gauge',
                  st == 200 and 'scenario="forecast"' not in text and 'evr_csdb_planned_stops{scenario="default"}' in text,
                  st)
            st, text, _ = call(server.metrics_base, 'GET', '/metrics')
            check('csdb: --metrics-listen serves /metrics', st == 200 and 'evr_grpc_requests_total{' in text, st)
            st, _, _ = call(server.metrics_base, 'POST', '/v1/waits', {})
            check('csdb: --metrics-listen serves nothing else', st == 404, st)


def main():
    router_server, csdb_server, query, dataset, openapi = sys.argv[1:6]
    if not os.path.exists(dataset):
        print(f'skipped: {dataset} not prepared (the Heidelberg inputs are not under EVR_DATA_DIR)')
        return 0
    work = work_dir('evr_http_api_')
    # The CSDB with a SQLite store, for its commit metrics.
    router, csdb = start_both(router_server, csdb_server, dataset, work, store=os.path.join(work, 'csdb.db'))
    try:
        info = check_router(router, query)
        check_router_errors(router)
        forecast_stops = check_csdb(csdb)
        check_openapi(router, csdb, openapi)
        if info:
            check_metrics(router, csdb, info, forecast_stops)
    finally:
        for s in (router, csdb):
            rc = s.stop()
            check(f'{s.name} stops cleanly on SIGTERM', rc == 0 and 'stopped cleanly' in s.log_text(),
                  f'rc {rc}\n{s.log_text()[-2000:]}')
        if not failures:
            shutil.rmtree(work, ignore_errors=True)
    print(f'{passes} passed, {len(failures)} failed')
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
