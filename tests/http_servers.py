"""router-server and csdb-server with --http-listen on loopback, for the HTTP tests (issue #17).

Both servers pick free ports (127.0.0.1:0) and write them to port files; the HTTP routes each
server logs at startup ("HTTP on ... (port N): GET /v1/dataset, ...") are kept for the OpenAPI
test. Only 127.0.0.1 is ever contacted.
"""
import json
import os
import re
import signal
import subprocess
import tempfile
import time
import urllib.error
import urllib.request

TOKEN = 'http-test-token'
# No proxy from the environment: the tests talk to loopback only.
OPENER = urllib.request.build_opener(urllib.request.ProxyHandler({}))


class Server:
    def __init__(self, name, argv, work, metrics_listen=False):
        self.name = name
        self.port_file = os.path.join(work, f'{name}.port')
        self.http_port_file = os.path.join(work, f'{name}.http-port')
        self.metrics_port_file = os.path.join(work, f'{name}.metrics-port')
        self.log_path = os.path.join(work, f'{name}.log')
        self.log = open(self.log_path, 'w')
        argv = argv + ['--listen', '127.0.0.1:0', '--port-file', self.port_file, '--http-listen', '127.0.0.1:0',
                       '--http-port-file', self.http_port_file, '--log-level', 'info']
        if metrics_listen:
            argv += ['--metrics-listen', '127.0.0.1:0', '--metrics-port-file', self.metrics_port_file]
        self.proc = subprocess.Popen(argv, stdout=self.log, stderr=subprocess.STDOUT)
        deadline = time.time() + 120
        wanted = [self.port_file, self.http_port_file] + ([self.metrics_port_file] if metrics_listen else [])
        while not all(os.path.exists(f) for f in wanted):
            if self.proc.poll() is not None or time.time() > deadline:
                raise RuntimeError(f'{name} did not start:\n{self.log_text()}')
            time.sleep(0.1)
        self.grpc_port = int(open(self.port_file).read())
        self.http_port = int(open(self.http_port_file).read())
        self.base = f'http://127.0.0.1:{self.http_port}'
        self.metrics_base = None
        if metrics_listen:
            self.metrics_base = f'http://127.0.0.1:{int(open(self.metrics_port_file).read())}'

    def log_text(self):
        self.log.flush()
        return open(self.log_path).read()

    def routes(self):
        """The routes the server logged as served, as a set of (METHOD, path)."""
        m = re.search(r'HTTP on \S+ \(port \d+\): (.*)', self.log_text())
        if not m:
            raise RuntimeError(f'{self.name} logged no HTTP routes:\n{self.log_text()}')
        return {tuple(r.split(' ', 1)) for r in m.group(1).strip().split(', ')}

    def stop(self):
        """SIGTERM; returns the exit code."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        try:
            return self.proc.wait(timeout=60)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            return -9


def start_both(router_server, csdb_server, dataset, work, web_dir=None, map_csdb=False, store='none'):
    # The CSDB also serves /metrics alone on a port of its own (--metrics-listen).
    csdb = Server('csdb', [csdb_server, '--store', store, '--dataset', dataset, '--token', TOKEN], work,
                  metrics_listen=True)
    router_argv = [router_server, '--dataset', dataset, '--csdb', f'127.0.0.1:{csdb.grpc_port}', '--threads', '2']
    if web_dir:
        router_argv += ['--web-dir', web_dir]
    if map_csdb:  # the map page colours stations by the CSDB's waits
        router_argv += ['--map-csdb-url', csdb.base]
    try:
        router = Server('router', router_argv, work)
    except Exception:
        csdb.stop()
        raise
    return router, csdb


def call(base, method, path, body=None, content_type='application/json', headers=None, raw=None):
    """(status, parsed JSON or text, headers) of one HTTP call; errors are answers too."""
    data = raw if raw is not None else (json.dumps(body).encode() if body is not None else None)
    req = urllib.request.Request(base + path, data=data, method=method)
    if data is not None and content_type:
        req.add_header('Content-Type', content_type)
    for k, v in (headers or {}).items():
        req.add_header(k, v)
    try:
        with OPENER.open(req, timeout=120) as resp:
            status, text, hdrs = resp.status, resp.read().decode(), resp.headers
    except urllib.error.HTTPError as e:
        status, text, hdrs = e.code, e.read().decode(), e.headers
    try:
        return status, json.loads(text), hdrs
    except ValueError:
        return status, text, hdrs


def work_dir(prefix):
    return tempfile.mkdtemp(prefix=prefix)
