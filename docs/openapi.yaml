openapi: 3.0.3
info:
  title: evroute HTTP/JSON API
  version: 0.1.0
  description: |
    router-server and csdb-server serve their gRPC API (proto/router.proto, proto/csdb.proto) also
    as HTTP/JSON when started with `--http-listen HOST:PORT` (off by default). Request and response
    bodies are the proto messages in protobuf's JSON mapping: fields by their proto names
    (`battery_kwh`; the lowerCamel JSON names are accepted too), enums by name
    (`STRATEGY_ADAPTIVE`), 64-bit integers as strings, fields at their default value left out.
    Unknown fields are an error. Every call is the gRPC method behind it, called in process.

    Each operation's `x-evr-server` names the server that serves it (`router` or `csdb`).

    Errors are `{"code": "NOT_FOUND", "message": "..."}` with the gRPC status code's name; HTTP
    statuses: INVALID_ARGUMENT 400, UNAUTHENTICATED 401, NOT_FOUND 404, ALREADY_EXISTS 409,
    FAILED_PRECONDITION 422 (e.g. an unreachable destination), RESOURCE_EXHAUSTED 429,
    UNAVAILABLE 503, DEADLINE_EXCEEDED 504, others 500. A body that is not JSON of the request
    message is 400, a body over the server's limit (router 4 MiB, CSDB 16 MiB) 413, a content type
    other than application/json 415 (curl's default application/x-www-form-urlencoded is read as
    JSON too, so that `curl -d '{...}'` works). Every HTTP call has a 60 s deadline.

    CSDB write methods need `Authorization: Bearer TOKEN` when csdb-server runs with `--token`,
    exactly as over gRPC. The CSDB's answers carry `Access-Control-Allow-Origin: *` (and OPTIONS
    preflights are answered), so that the router's map page can ask it for waits.
servers:
  - url: http://127.0.0.1:8080
    description: router-server --http-listen 127.0.0.1:8080
  - url: http://127.0.0.1:8081
    description: csdb-server --http-listen 127.0.0.1:8081
components:
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
  schemas:
    Error:
      type: object
      required: [code, message]
      properties:
        code: {type: string, example: INVALID_ARGUMENT}
        message: {type: string}
    LatLng:
      type: object
      properties:
        lat: {type: number}
        lng: {type: number}
    Waypoint:
      type: object
      description: exactly one of location, station ("stations/{id}") or node
      properties:
        location: {$ref: '#/components/schemas/LatLng'}
        station: {type: string, example: stations/12}
        node: {type: integer}
    PlanChargingRouteRequest:
      type: object
      description: evr.router.v1.PlanChargingRouteRequest
      required: [origin, destination, vehicle]
      properties:
        origin: {$ref: '#/components/schemas/Waypoint'}
        destination: {$ref: '#/components/schemas/Waypoint'}
        departure_time: {type: number, description: 'epoch seconds; 0: now'}
        vehicle:
          type: object
          properties:
            preset: {type: string}
            battery_kwh: {type: number}
            initial_soc: {type: number}
            reserve_soc: {type: number}
            end_soc: {type: number, description: 'charging ends here, the most a stop charges to; default 0.99'}
            max_charge_kw: {type: number}
            min_arrival_soc: {type: number, description: 'least SOC at the destination, [0, 1]; default 0'}
            min_charger_arrival_soc: {type: number, description: 'least SOC at each charging stop, [0, 1]; default 0'}
            aux_power_kw: {type: number, description: 'auxiliary power (kW, [0, 100]), adds aux_power_kw x driving time; default 0'}
            consumption_factor: {type: number, description: 'factor on B(v) energy, (0, 10]; default 1'}
            connectors:
              type: array
              description: >-
                the connectors the car takes (the planner stops only where a point fits, and asks
                the CSDB for waits over those points); empty (default): every point
              items:
                type: string
                enum: [CONNECTOR_TYPE2, CONNECTOR_CCS, CONNECTOR_CHADEMO, CONNECTOR_TESLA, CONNECTOR_SCHUKO,
                       CONNECTOR_TYPE1, CONNECTOR_CEE, CONNECTOR_OTHER]
            max_ac_kw: {type: number, description: 'AC charging cap in kW; default none (a preset may set it)'}
            max_dc_kw: {type: number, description: 'DC charging cap in kW; default none (a preset may set it)'}
        strategy:
          type: string
          enum: [STRATEGY_UNSPECIFIED, STRATEGY_ADAPTIVE, STRATEGY_MIN_CHARGE, STRATEGY_CHARGE_80,
                 STRATEGY_FULL_CHARGE, STRATEGY_FASTEST, STRATEGY_ECONOMIC]
        station_filter: {type: object}
        csdb: {type: object, description: evr.router.v1.CsdbOptions}
        geometry:
          type: object
          properties:
            polyline: {type: boolean}
            geojson: {type: boolean}
            nodes: {type: boolean}
        max_snap_distance_m: {type: number}
        stop_overhead_s: {type: number, description: 'seconds added to every charging stop, [0, 86400]; default 0'}
        vias:
          type: array
          description: 'intermediate waypoints, in order, at most 25'
          items:
            type: object
            properties:
              point: {$ref: '#/components/schemas/Waypoint'}
              dwell_s: {type: number, description: 'seconds there, [0, 86400]; default 0'}
        alternatives: {type: integer, description: 'further plans with other stations, at most 5; default 0'}
    PlanChargingRouteResponse:
      type: object
      description: evr.router.v1.PlanChargingRouteResponse (legs, stops, totals, stats)
    ComputeParetoRoutesRequest:
      type: object
      description: evr.router.v1.ComputeParetoRoutesRequest
    ComputeParetoRoutesResponse:
      type: object
      description: evr.router.v1.ComputeParetoRoutesResponse
    DatasetInfo:
      type: object
      description: evr.router.v1.DatasetInfo
    ComputeReachableRangeRequest:
      type: object
      description: evr.router.v1.ComputeReachableRangeRequest
    ComputeReachableRangeResponse:
      type: object
      description: evr.router.v1.ComputeReachableRangeResponse
    Message:
      type: object
      description: the evr.csdb.v1 message the operation names
  responses:
    Error:
      description: an error (see the description above for the statuses)
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    Ok:
      description: the method's response message
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Message'}
  parameters:
    Scenario:
      name: scenario
      in: query
      schema: {type: string, example: scenarios/default}
  requestBodies:
    Message:
      required: false
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Message'}
paths:
  /:
    get:
      x-evr-server: router
      summary: The map page (Leaflet, the data set's own roads, stations and plans)
      responses:
        '200': {description: HTML, content: {text/html: {}}}
  /web/{file}:
    get:
      x-evr-server: router
      summary: The map page's scripts and styles (router-server --web-dir)
      parameters:
        - {name: file, in: path, required: true, schema: {type: string}, example: map.js}
      responses:
        '200': {description: the file}
        '404': {$ref: '#/components/responses/Error'}
  /leaflet/{file}:
    get:
      x-evr-server: router
      summary: Leaflet from Debian's libjs-leaflet (router-server --leaflet-dir)
      parameters:
        - {name: file, in: path, required: true, schema: {type: string}, example: leaflet.js}
      responses:
        '200': {description: the file}
        '404': {$ref: '#/components/responses/Error'}
  /metrics:
    get:
      x-evr-server: [router, csdb]
      summary: Prometheus metrics (text exposition format 0.0.4); docs/metrics.md lists them
      description: Also served alone on --metrics-listen ADDR.
      responses:
        '200': {description: metrics, content: {text/plain: {}}}
  /v1/plan:
    post:
      x-evr-server: router
      summary: Router.PlanChargingRoute
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/PlanChargingRouteRequest'}
            example:
              origin: {location: {lat: 49.41, lng: 8.69}}
              destination: {location: {lat: 49.38, lng: 8.66}}
              vehicle: {battery_kwh: 40}
              strategy: STRATEGY_ADAPTIVE
      responses:
        '200':
          description: the plan
          content:
            application/json:
              schema: {$ref: '#/components/schemas/PlanChargingRouteResponse'}
        default: {$ref: '#/components/responses/Error'}
  /v1/pareto:
    post:
      x-evr-server: router
      summary: Router.ComputeParetoRoutes
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/ComputeParetoRoutesRequest'}
      responses:
        '200':
          description: the Pareto-optimal routes
          content:
            application/json:
              schema: {$ref: '#/components/schemas/ComputeParetoRoutesResponse'}
        default: {$ref: '#/components/responses/Error'}
  /v1/range:
    post:
      x-evr-server: router
      summary: Router.ComputeReachableRange
      description: |
        The nodes a car reaches from `origin` with its SOC, without charging or with up to
        `max_charging_stops` (0..10) stops, and their outline as a GeoJSON Polygon Feature
        (docs/router.md "Reachable range").
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/ComputeReachableRangeRequest'}
            example:
              origin: {location: {lat: 53.55, lng: 9.99}}
              vehicle: {battery_kwh: 40, initial_soc: 0.8, reserve_soc: 0.1}
              max_charging_stops: 1
      responses:
        '200':
          description: the reachable nodes' counts and outline
          content:
            application/json:
              schema: {$ref: '#/components/schemas/ComputeReachableRangeResponse'}
        default: {$ref: '#/components/responses/Error'}
  /v1/dataset:
    get:
      x-evr-server: router
      summary: Router.GetDatasetInfo
      parameters:
        - {name: include_stations, in: query, schema: {type: boolean}}
      responses:
        '200':
          description: the data set
          content:
            application/json:
              schema: {$ref: '#/components/schemas/DatasetInfo'}
        default: {$ref: '#/components/responses/Error'}
  /v1/network:
    get:
      x-evr-server: router
      summary: The data set's roads simplified for a map zoom (the map page's base layer)
      description: |
        Node-to-node segments whose ends lie in different cells of a grid about three pixels wide
        at `zoom`, one per pair of cells: `{"zoom": 12, "cell_deg": 0.0003, "lines": [lat, lng,
        lat, lng, ...]}`.
      parameters:
        - {name: zoom, in: query, schema: {type: integer, minimum: 0, maximum: 18, default: 12}}
      responses:
        '200': {description: the segments, content: {application/json: {}}}
        default: {$ref: '#/components/responses/Error'}
  /v1/map-config:
    get:
      x-evr-server: router
      summary: 'What the map page needs to know: {"csdb_url": "..."} (router-server --map-csdb-url)'
      responses:
        '200': {description: the page's settings, content: {application/json: {}}}
  /v1/waits:
    post:
      x-evr-server: csdb
      summary: Csdb.EstimateWaits
      description: >-
        `connectors` (uint32, default 0 = any point, the paper's model) is the asking car's connector
        bitmask: 1 Type 2, 2 CCS, 4 CHAdeMO, 8 Tesla, 16 Schuko, 32 Type 1, 64 CEE, 128 other (bit v - 1
        of router.proto's Connector v). Each wait is then FCFS among the points that fit it; bits
        above 128 are INVALID_ARGUMENT.
      requestBody: {$ref: '#/components/requestBodies/Message'}
      responses:
        '200': {$ref: '#/components/responses/Ok'}
        default: {$ref: '#/components/responses/Error'}
  /v1/wait-profiles:
    post:
      x-evr-server: csdb
      summary: Csdb.EstimateWaitProfiles
      description: >-
        `connectors` (uint32, default 0 = any point, the paper's model) is the asking car's connector
        bitmask: 1 Type 2, 2 CCS, 4 CHAdeMO, 8 Tesla, 16 Schuko, 32 Type 1, 64 CEE, 128 other (bit v - 1
        of router.proto's Connector v). Each profile is then FCFS among the points that fit it; bits
        above 128 are INVALID_ARGUMENT.
      requestBody: {$ref: '#/components/requestBodies/Message'}
      responses:
        '200': {$ref: '#/components/responses/Ok'}
        default: {$ref: '#/components/responses/Error'}
  /v1/stations:
    get:
      x-evr-server: csdb
      summary: Csdb.ListStations
      parameters:
        - {name: page_size, in: query, schema: {type: integer}}
        - {name: page_token, in: query, schema: {type: string}}
      responses:
        '200': {$ref: '#/components/responses/Ok'}
        default: {$ref: '#/components/responses/Error'}
  /v1/stations/{id}:
    get:
      x-evr-server: csdb
      summary: Csdb.GetStation (live charge point state, hourly utilization and the next hours' forecast waits)
      description: >-
        evr.csdb.v1.Station. `forecast` holds the EstimateWaits answer for arrivals at now, now + 1 h,
        ..., now + forecast_hours h (`arrival_time`, `estimate` {wait, charge_start_time,
        in_service}), computed by the same service code as POST /v1/waits. Each of
        `charge_points` has `connectors`, its bitmask as in POST /v1/waits (0: not known).
      parameters:
        - {name: id, in: path, required: true, schema: {type: integer}, example: 0}
        - {$ref: '#/components/parameters/Scenario'}
        - {name: now, in: query, schema: {type: number}}
        - name: forecast_hours
          in: query
          description: hours of forecast after now (0 turns it off); over HTTP the default is 6, over gRPC 0
          schema: {type: integer, minimum: 0, maximum: 168, default: 6}
        - name: use_statistics
          in: query
          description: add the statistical stops to the planned ones, as in POST /v1/waits
          schema: {type: boolean, default: false}
      responses:
        '200': {$ref: '#/components/responses/Ok'}
        default: {$ref: '#/components/responses/Error'}
  /v1/scenarios:
    get:
      x-evr-server: csdb
      summary: Csdb.ListScenarios
      responses:
        '200': {$ref: '#/components/responses/Ok'}
        default: {$ref: '#/components/responses/Error'}
    post:
      x-evr-server: csdb
      summary: Csdb.CreateScenario (write)
      security: [{bearer: []}]
      requestBody: {$ref: '#/components/requestBodies/Message'}
      responses:
        '200': {$ref: '#/components/responses/Ok'}
        default: {$ref: '#/components/responses/Error'}
  /v1/scenarios/{name}:
    get:
      x-evr-server: csdb
      summary: Csdb.GetScenario
      parameters:
        - {name: name, in: path, required: true, schema: {type: string}, example: default}
      responses:
        '200': {$ref: '#/components/responses/Ok'}
        default: {$ref: '#/components/responses/Error'}
    delete:
      x-evr-server: csdb
      summary: Csdb.DeleteScenario (write)
      security: [{bearer: []}]
      parameters:
        - {name: name, in: path, required: true, schema: {type: string}, example: default}
      responses:
        '200': {$ref: '#/components/responses/Ok'}
        default: {$ref: '#/components/responses/Error'}
  /v1/scenarios/{name}:reset:
    post:
      x-evr-server: csdb
      summary: Csdb.ResetScenario (write; the body may set keep_statistics)
      security: [{bearer: []}]
      parameters:
        - {name: name, in: path, required: true, schema: {type: string}, example: default}
      requestBody: {$ref: '#/components/requestBodies/Message'}
      responses:
        '200': {$ref: '#/components/responses/Ok'}
        default: {$ref: '#/components/responses/Error'}
  /v1/stops:announce:
    post:
      x-evr-server: csdb
      summary: Csdb.AnnounceStops (write)
      description: >-
        `connectors` (uint32, default 0 = any point) is the announcing car's connector bitmask, as in
        POST /v1/waits: each stop takes the soonest free point that fits it (FCFS in arrival order);
        a stop at a station without a fitting point occupies none.
      security: [{bearer: []}]
      requestBody: {$ref: '#/components/requestBodies/Message'}
      responses:
        '200': {$ref: '#/components/responses/Ok'}
        default: {$ref: '#/components/responses/Error'}
  /v1/stops:cancel:
    post:
      x-evr-server: csdb
      summary: Csdb.CancelStops (write)
      security: [{bearer: []}]
      requestBody: {$ref: '#/components/requestBodies/Message'}
      responses:
        '200': {$ref: '#/components/responses/Ok'}
        default: {$ref: '#/components/responses/Error'}
  /v1/vehicles/{vehicle}/stops:
    get:
      x-evr-server: csdb
      summary: Csdb.ListVehicleStops
      parameters:
        - {name: vehicle, in: path, required: true, schema: {type: string}, example: car-1}
        - {$ref: '#/components/parameters/Scenario'}
      responses:
        '200': {$ref: '#/components/responses/Ok'}
        default: {$ref: '#/components/responses/Error'}
  /v1/status:
    post:
      x-evr-server: csdb
      summary: Csdb.ReportStatus (write)
      security: [{bearer: []}]
      requestBody: {$ref: '#/components/requestBodies/Message'}
      responses:
        '200': {$ref: '#/components/responses/Ok'}
        default: {$ref: '#/components/responses/Error'}
  /v1/statistics:
    get:
      x-evr-server: csdb
      summary: Csdb.ExportStatistics
      parameters:
        - {$ref: '#/components/parameters/Scenario'}
      responses:
        '200': {$ref: '#/components/responses/Ok'}
        default: {$ref: '#/components/responses/Error'}
  /v1/statistics:import:
    post:
      x-evr-server: csdb
      summary: Csdb.ImportStatistics (write)
      security: [{bearer: []}]
      requestBody: {$ref: '#/components/requestBodies/Message'}
      responses:
        '200': {$ref: '#/components/responses/Ok'}
        default: {$ref: '#/components/responses/Error'}
