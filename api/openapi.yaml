openapi: 3.1.0
jsonSchemaDialect: https://json-schema.org/draft/2020-12/schema
info:
  title: vsplan planning service
  version: 1.0.0
  license:
    name: Apache License 2.0
    identifier: Apache-2.0
  summary: Certified camera paths for visual servoing, planned from two views.
  description: |
    `vsplan-server` estimates the relative pose and the 3D structure of a
    target seen from an initial and a desired camera pose, plans a camera path
    between the two that keeps every constraint (image margin, depth, dead
    zone, obstacles, workspace) for every instant of the path, and certifies
    it with the exact minimum of every constraint over the continuous path.

    This document is the source of truth of the wire contract; the server
    serves it at `GET /openapi.yaml` and the contract tests
    (`tests/contract/contract_test.py`) check every response of the real server
    against it.

    ## Conventions

    * **Frames.** `T_a_b` is the pose of frame b in frame a: it maps points of
      b into a, `p_a = R_a_b p_b + t_a_b`. The reference frame of a plan is the
      **initial camera frame**: obstacles, workspace half-spaces and the
      returned trajectory are expressed there unless a field says otherwise.
      Camera axes: x right, y down, z forward (along the optical axis).
      `R_initial_desired`, `t_initial_desired` give the desired camera in the
      initial camera frame (Shen–Chesi's {R, t}).
    * **Pixels.** (u, v) with u to the right and v down; pixel (0, 0) is the
      centre of the top-left pixel, so a pixel lies in
      [-0.5, width - 0.5] x [-0.5, height - 0.5].
    * **Units.** Metres, radians, pixels, seconds; every field name that
      carries a unit ends with it (`_m`, `_px`, `_s`, `_ms`, `_mps`,
      `_radps`). Lengths of a plan whose `metric` is false are in units of
      |t_initial_desired| instead of metres.
    * **Path parameter.** `w` in [0, 1] (Chesi's a): w = 0 is the initial
      camera, w = 1 the desired camera.
    * **Numbers** are JSON numbers written with full double precision; NaN
      and infinities are never written and are rejected on input.
    * **Strictness.** Every object of a request or a response has exactly the
      members listed here (`additionalProperties: false`): an unknown request
      field is a 400 `unknown_field`, and a response member that this document
      lacks is a contract violation.

    ## Errors

    Every error is an RFC 9457 problem, `application/problem+json`:
    `{"type": "https://vsplan.dev/problems/<code>", "title", "status",
    "detail", "code", "field"?, ...}`. `code` is stable and machine-readable
    (see the `ErrorCode` schema for every code and its HTTP status); `type`
    is the code's URI; `status` repeats the HTTP status code; `field`, when
    present, is the JSON Pointer (RFC 6901) of the offending request member
    (`""` is the whole document) or, for a query parameter, `/` followed by the
    parameter's name. A 400 on `POST /v1/plans` lists every violation found in
    `errors`, the top-level `code` and `field` repeating the first one.

    ## Routes outside the paths below

    Answers any route can give, listed under
    `x-vsplan-unmatched-route-responses`; each closes the connection except
    404 and 405.

    * A request that is not valid HTTP/1.1: **400** `bad_request`
      (`#/components/responses/BadRequest`). Framing is strict, as a
      request framed two ways is how requests are smuggled: lines end with
      CRLF, no whitespace before a field's colon, no obsolete line folding,
      exactly one `Host` in HTTP/1.1, `Content-Length` digits only (every
      copy equal), `Transfer-Encoding` only `chunked`, never with
      `Content-Length` and never in HTTP/1.0, a target in origin form.
    * A bearer token is configured (`VSPLAN_API_TOKEN` or `--api-token-file`)
      and the request to any route but `/healthz` and `/readyz` lacks it:
      **401** `unauthorized` with `WWW-Authenticate: Bearer realm="vsplan"`
      (`#/components/responses/Unauthorized`). Every operation that needs
      the token says so (`security`: `apiToken`) and lists this 401; a path
      with no route gets it too, before its 404.
    * A path that matches no route: **404** `not_found`
      (`#/components/responses/NotFound`).
    * A known path with a method it does not have, whatever the method
      (`OPTIONS`, `TRACE`, `PROPFIND`, ...): **405** `method_not_allowed` with
      an `Allow` header listing the path's methods
      (`#/components/responses/MethodNotAllowed`).
    * The request head not received within `--header-timeout-ms` (default
      10000) of its first byte, or its body within `--body-timeout-ms`
      (default 30000) of the end of its head: **408** `request_timeout`
      (`#/components/responses/RequestTimeout`).
    * A `POST`, `PUT` or `PATCH` with neither `Content-Length` nor
      `Transfer-Encoding: chunked`: **411** `length_required`
      (`#/components/responses/LengthRequired`).
    * A request line longer than 8192 bytes: **414** `uri_too_long`
      (`#/components/responses/UriTooLong`).
    * A per-client rate limit is configured (`--rate-limit-rps`) and the
      client's address is over it: **429** `rate_limited` with `Retry-After`
      seconds (`#/components/responses/RateLimited`); `/healthz` and
      `/readyz` are never limited.
    * A request head larger than `--max-header-bytes` (default 32768) or with
      more than `--max-header-fields` (default 100) fields: **431**
      `header_fields_too_large` (`#/components/responses/HeaderFieldsTooLarge`).
    * `--max-connections` (default 1024) connections are open and none is
      waiting for a request: **503** `overloaded` with `Retry-After`, at
      once (`#/components/responses/Overloaded`).

    ## Limits and service behaviour

    Every limit is enforced as the bytes that break it arrive, before the
    rest is read.

    * Request bodies above `--max-body-bytes` (default 1 MiB = 1048576 bytes)
      get 413 `payload_too_large`: for a `Content-Length` as soon as the head
      is read (no `100 Continue` is sent first), for a chunked body at the
      chunk that passes the limit. A request body whose `Content-Type` is not
      `application/json` (parameters such as `charset=utf-8` are allowed)
      gets 415 `unsupported_media_type`.
    * A request has at most 128 correspondences, 64 obstacles and 64
      workspace half-spaces, and its metric values are within 1e4 m (the
      schemas' `maxItems`, `minimum` and `maximum`): 400 `out_of_range` at
      the array or value otherwise.
    * Connections: one keep-alive connection serves at most
      `--max-requests-per-connection` (default 1000) requests, in order
      (pipelining is supported); it is closed after `--keep-alive-timeout-ms`
      (default 5000) without a request, or when a response has not been sent
      within `--write-timeout-ms` (default 30000). A client that half-closes
      its connection after a request still gets the answer. HTTP/1.0
      connections close after each response.
    * Plans are computed in single-threaded planning worker processes
      (`--workers`, default: the number of cores). `planner.time_limit_ms`
      is the budget of estimation and planning together, at most
      `--max-plan-time-ms` (default 2000). A request that exceeds
      `--request-timeout-ms` (default 10000) gets 503 `deadline_exceeded`
      and its worker is replaced; plan requests beyond the workers and
      `--max-queued-plans` (default 32) waiting for them get 503
      `overloaded` with `Retry-After` at once; with no worker running, a plan
      request gets 503 `not_ready` (and `GET /readyz` is 503); a worker
      process that dies while planning a request gets that request a 500
      `solver_crashed` (the worker is restarted and the crash counted in the
      metrics). Workers that die idle are replaced at once, and a request
      whose worker died before it took the request is sent to another. A
      worker's address space is limited to `--worker-memory-bytes` (default
      1 GiB); a plan that needs more gets 507 `out_of_memory`.
    * Plans are stored in memory, at most `--plan-store-size` of them (default
      1000) and `--plan-store-bytes` of them (default 256 MiB), the least
      recently used dropped first: a `GET` of a dropped plan is a 404
      `plan_not_found`.
    * `/healthz`, `/readyz` and `/metrics` are answered by threads reserved
      for them, so no plan load or queue of requests delays them.
    * On SIGTERM the server stops accepting connections, answers every
      request it has received or is receiving (with `Connection: close`),
      and exits 0, within `--drain-timeout-ms` (default 15000).
    * Planning is deterministic: the same request gives the same plan (only
      `id` and `timings_ms` differ).
servers:
  - url: http://127.0.0.1:8080
    description: A local vsplan-server with its default flags.
tags:
  - name: plans
    description: Plan, fetch and draw certified camera paths.
  - name: executions
    description: Run a plan on a robot over DDS and follow it.
  - name: operations
    description: Health, readiness, metrics and this document.
x-vsplan-unmatched-route-responses:
  '400':
    $ref: '#/components/responses/BadRequest'
  '401':
    $ref: '#/components/responses/Unauthorized'
  '404':
    $ref: '#/components/responses/NotFound'
  '405':
    $ref: '#/components/responses/MethodNotAllowed'
  '408':
    $ref: '#/components/responses/RequestTimeout'
  '411':
    $ref: '#/components/responses/LengthRequired'
  '414':
    $ref: '#/components/responses/UriTooLong'
  '429':
    $ref: '#/components/responses/RateLimited'
  '431':
    $ref: '#/components/responses/HeaderFieldsTooLarge'
  '503':
    $ref: '#/components/responses/Overloaded'

paths:
  /v1/plans:
    post:
      tags: [plans]
      operationId: createPlan
      security:
        - apiToken: []
      summary: Estimate, plan and certify a camera path.
      description: |
        Decodes and validates the request (400 on any violation, all of them
        listed), estimates the relative pose and structure from the
        correspondences, plans a path with the chosen method and certifies it.
        A certified plan is stored and returned (201) with its `id`; a request
        that is valid but cannot be planned — estimation fails, a metric
        constraint without scale, a method that cannot plan the scene, or a
        plan that was computed but not certified — is a 422 problem, which for
        a computed plan carries its margins and binding constraint.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/PlanRequest'
            examples:
              pinhole-dice-obstacle:
                summary: The request `vsplan synth tests/data/scenarios/pinhole-dice-obstacle.json` renders
                value:
                  camera: {cx: 338.0, cy: 250.0, fx: 430.0, fy: 275.0, height: 480, model: pinhole, width: 640}
                  constraints:
                    image_margin_px: 5.0
                    obstacles:
                      - center_m: [0.21, -0.025, 0.09]
                        safe_distance_m: 0.08
                  correspondences:
                    - {desired: [160.0500850487074, 224.12484369727267], initial: [217.5132444070271, 218.72866989412506]}
                    - {desired: [177.2653005981768, 244.32081060197805], initial: [246.39014503956957, 239.56796986443933]}
                    - {desired: [232.9763532477612, 249.2361841452058], initial: [306.5008494596581, 245.82860006268402]}
                    - {desired: [247.5677289488601, 260.10225577363383], initial: [320.7697900057513, 254.7886969051201]}
                    - {desired: [263.45873778473464, 271.8529521926463], initial: [332.86408423895506, 263.59688390353824]}
                    - {desired: [245.24376033025638, 220.29658752018452], initial: [400.40883231255646, 210.5661934680453]}
                    - {desired: [244.6506196651541, 245.74449490484062], initial: [400.4816594421218, 233.9278283287477]}
                    - {desired: [278.1737302979503, 220.46765390312106], initial: [430.06681275057815, 210.51371403518766]}
                    - {desired: [277.7053863370104, 247.32439163716234], initial: [431.66925903424715, 234.88874011448232]}
                  planner: {method: maxmin, rotation_degree: 2, translation_degree: 2}
                  scale: {distance_m: 0.4596737973824481}
      responses:
        '201':
          description: The certified plan, stored under `id`.
          headers:
            Location:
              description: The plan's URL path, `/v1/plans/{id}`.
              required: true
              schema:
                type: string
                pattern: '^/v1/plans/[A-Za-z0-9_-]{1,64}$'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Plan'
              examples:
                pinhole-dice-obstacle:
                  $ref: '#/components/examples/DicePlan'
        '400':
          description: The request is not valid (every violation is listed in `errors`).
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/RequestProblem'
              examples:
                unknown-field:
                  summary: A member the request format does not have
                  value:
                    type: https://vsplan.dev/problems/unknown_field
                    title: Unknown field
                    status: 400
                    detail: /camera/focal is not a field of this object
                    code: unknown_field
                    field: /camera/focal
                    errors:
                      - {code: unknown_field, field: /camera/focal, message: '/camera/focal is not a field of this object'}
                empty-correspondences:
                  summary: An empty correspondence list
                  value:
                    type: https://vsplan.dev/problems/too_few_correspondences
                    title: Too few correspondences
                    status: 400
                    detail: '/correspondences: 0 correspondences given; at least 4 are needed (4 for a planar target or a known target model, 8 for a general scene)'
                    code: too_few_correspondences
                    field: /correspondences
                    errors:
                      - code: too_few_correspondences
                        field: /correspondences
                        message: '/correspondences: 0 correspondences given; at least 4 are needed (4 for a planar target or a known target model, 8 for a general scene)'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '413':
          description: The body is larger than `--max-body-bytes` (default 1 MiB), by its Content-Length or as its chunks arrive.
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/PayloadTooLargeProblem'
        '415':
          description: The `Content-Type` of the body is not `application/json`.
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/UnsupportedMediaTypeProblem'
        '422':
          description: |
            The request is valid but cannot be planned: estimation failed on the
            data, a constraint needs a metric scale the request does not give,
            the method cannot plan this scene, or a plan was computed but not
            certified (then `margins`, `binding` and `plan_status` are given).
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/UnplannableProblem'
              examples:
                scale-required:
                  summary: The dice request without its `scale`
                  value:
                    type: https://vsplan.dev/problems/scale_required
                    title: Scale required
                    status: 422
                    detail: 'obstacles needs metric translation: give target_model or scale.distance_m (the essential matrix fixes the translation only up to scale)'
                    code: scale_required
                infeasible:
                  summary: The dice request with `constraints.image_margin_px` 200
                  value:
                    type: https://vsplan.dev/problems/infeasible
                    title: Plan not certified
                    status: 422
                    detail: the best path found breaks image_px of point 0 (left side) at w = 1
                    code: infeasible
                    plan_status: infeasible
                    method: maxmin
                    features: {given: 9, kept: 9, rejected: []}
                    margins:
                      depth_m: {index: 7, lower_bound: 0.4900906007986136, required: 0.0, slack: 0.77495166721472, value: 0.4900910908897045, w: 1.0}
                      image_px: {index: 0, lower_bound: 160.0500450987926, required: 200.0, side: left, slack: -0.1664581454216975, value: 160.05008504870756, w: 1.0}
                      obstacle_m: {index: 0, lower_bound: 0.06678517587948117, required: 0.08, slack: -0.1651853015064854, value: 0.06678518909429208, w: 0.49933053200815214}
                    binding: {index: 0, kind: image_px, lower_bound: 160.0500450987926, required: 200.0, side: left, slack: -0.1664581454216975, value: 160.05008504870756, w: 1.0}
        '500':
          description: A planning worker process died while planning this request (the server lives on).
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/ServerErrorProblem'
        '503':
          description: |
            The request exceeded `--request-timeout-ms` (its worker was freed),
            no planning worker is running, or every worker is busy and
            `--max-queued-plans` requests already wait (`overloaded`, with
            `Retry-After`).
          headers:
            Retry-After:
              description: Seconds after which to retry (with `overloaded`).
              schema:
                type: string
                pattern: '^[0-9]+$'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/ServiceUnavailableProblem'
        '507':
          description: Planning this request needs more memory than a worker may use (`--worker-memory-bytes`); the worker lives on.
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/InsufficientStorageProblem'

  /v1/plans/{id}:
    parameters:
      - $ref: '#/components/parameters/PlanId'
    get:
      tags: [plans]
      operationId: getPlan
      security:
        - apiToken: []
      summary: A stored plan.
      description: The body of the 201 that created it, unchanged.
      responses:
        '200':
          description: The stored plan.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Plan'
              examples:
                pinhole-dice-obstacle:
                  $ref: '#/components/examples/DicePlan'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/PlanNotFound'

  /v1/plans/{id}/plot.svg:
    parameters:
      - $ref: '#/components/parameters/PlanId'
    get:
      tags: [plans]
      operationId: plotPlan
      security:
        - apiToken: []
      summary: A picture of a stored plan.
      description: |
        An SVG document a person can read at a glance. The image view draws
        the image rectangle with the margin band and the dead zone, and every
        feature's planned pixel trajectory as exactly one
        `<path class="feature-trajectory">` per entry of the plan's
        `image_trajectories`, with its initial (o) and desired (x) pixels. The
        path view draws the 3D camera path in the initial camera frame with
        camera frusta at a few w, the target points and the obstacle spheres
        (it has no `feature-trajectory` path).
      parameters:
        - name: view
          in: query
          required: false
          description: Which panels to draw; both side by side when absent.
          schema:
            type: string
            enum: [image, path, both]
            default: both
      responses:
        '200':
          description: The plot.
          content:
            image/svg+xml:
              schema:
                type: string
                description: An SVG 1.1 document (root element `svg` in the `http://www.w3.org/2000/svg` namespace).
        '400':
          description: A query parameter has a value it cannot take (`field` is `/` + the parameter's name).
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/ParameterProblem'
              examples:
                bad-view:
                  value:
                    type: https://vsplan.dev/problems/invalid_parameter
                    title: Invalid parameter
                    status: 400
                    detail: 'view must be one of image, path, both; got "side"'
                    code: invalid_parameter
                    field: /view
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/PlanNotFound'

  /v1/plans/{id}/executions:
    post:
      tags: [executions]
      operationId: startExecution
      security:
        - apiToken: []
      summary: Run a stored plan on a robot over DDS.
      description: |
        Sends the plan once to the robot `robot_id` over DDS (TrackingPlan,
        api/dds/idl/vsplan_tracking.idl), starts it (ExecutionControl START,
        re-sent until the robot's feedback names the execution), then streams
        only the clock of Shen–Chesi (42), w = 1 − e^(−λ1 t), at `rate_hz`
        until the final reference and the robot's `converged`, a robot-side
        stop, a cancel, `timeout_s`, or the robot's loss. The execution runs in
        the server process and survives the HTTP client going away; follow it
        with `GET /v1/executions/{id}`. For several replicas, prefer
        `POST /v1/executions` with the plan inline (no plan store is shared).
      parameters:
        - $ref: '#/components/parameters/PlanId'
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/ExecutionRequest'
            example: {robot_id: r1, rate_hz: 100, lambda1: 0.5, lambda2: 2.0, timeout_s: 120}
      responses:
        '202':
          $ref: '#/components/responses/ExecutionStarted'
        '400':
          $ref: '#/components/responses/BadExecutionRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/PlanNotFound'
        '409':
          $ref: '#/components/responses/RobotBusy'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '503':
          $ref: '#/components/responses/DdsUnavailable'

  /v1/executions:
    post:
      tags: [executions]
      operationId: startInlineExecution
      security:
        - apiToken: []
      summary: Run a plan given inline on a robot over DDS, or plan and run a request in one call.
      description: |
        With `plan`: as `POST /v1/plans/{id}/executions`, with the whole plan,
        as `POST /v1/plans` returned it: any replica can run it, since nothing
        depends on which replica stored the plan. `plan_id` is the plan's `id`
        (or `inline` without one). A plan that is not certified is refused
        (422 `plan_not_certified`) unless `allow_uncertified`; a plan the
        robot could not track is a 400 naming its field under `/plan`.

        With `request` (a POST /v1/plans body): a closed loop
        (docs/closed_loop.md). The execution estimates, plans and certifies
        its first revision before it answers; what two views leave open (the
        two poses of a planar target) is settled by a probe the robot follows
        by kinematics, certified under every hypothesis, then the estimate is
        resolved on the robot's third view and known motion and the plan made
        from there; as the robot tracks, it replans from what it sees
        (`replan`). The robot must report its kinematic pose (contract v2).
        Every revision's plan is stored (`revisions[].plan_id`).
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/InlineExecutionRequest'
      responses:
        '202':
          $ref: '#/components/responses/ExecutionStarted'
        '400':
          $ref: '#/components/responses/BadExecutionRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '409':
          $ref: '#/components/responses/RobotBusy'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '422':
          description: >-
            With `plan`: the plan is not certified and `allow_uncertified` is
            not true. With `request`: no first revision can be certified (the
            request's own 422 of POST /v1/plans, or `probe_not_separating`
            when no probe certified under every hypothesis separates them).
          content:
            application/problem+json:
              schema:
                oneOf:
                  - $ref: '#/components/schemas/PlanNotExecutableProblem'
                  - $ref: '#/components/schemas/UnplannableProblem'
        '503':
          $ref: '#/components/responses/DdsUnavailable'

  /v1/executions/{id}:
    get:
      tags: [executions]
      operationId: getExecution
      security:
        - apiToken: []
      summary: An execution's state and the robot's latest feedback.
      parameters:
        - $ref: '#/components/parameters/ExecutionId'
      responses:
        '200':
          description: The execution.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Execution'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/ExecutionNotFound'
        '503':
          $ref: '#/components/responses/DdsUnavailable'

  /v1/executions/{id}/cancel:
    post:
      tags: [executions]
      operationId: cancelExecution
      security:
        - apiToken: []
      summary: Stop an execution (ABORT to the robot, zero twist within one of its control periods).
      description: |
        The answer shows the execution after the abort was sent (`aborted`);
        an execution that already ended is left as it is (idempotent). No body.
      parameters:
        - $ref: '#/components/parameters/ExecutionId'
      responses:
        '200':
          description: The execution after the cancel.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Execution'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/ExecutionNotFound'
        '503':
          $ref: '#/components/responses/DdsUnavailable'

  /v1/executions/{id}/replan:
    post:
      tags: [executions]
      operationId: replanExecution
      security:
        - apiToken: []
      summary: A closed-loop execution replans from what the robot sees now.
      description: |
        The execution re-estimates from the robot's current view and its
        kinematics, plans from the camera's current pose and velocity,
        certifies, and hands the robot the new revision without stopping it
        (within the replan rate: the request is taken at once, the replan
        done within a second). The answer is the execution as it was when the
        request was taken; its `replans` then show the outcome. No body.
      parameters:
        - $ref: '#/components/parameters/ExecutionId'
      responses:
        '202':
          description: The replan is asked for.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Execution'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/ExecutionNotFound'
        '409':
          description: >-
            `not_replannable`: not a closed loop, already ended, or started
            with `replan` false.
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/NotReplannableProblem'
        '503':
          $ref: '#/components/responses/DdsUnavailable'

  /v1/executions/{id}/plot.svg:
    get:
      tags: [executions]
      operationId: getExecutionPlot
      security:
        - apiToken: []
      summary: Planned beside executed, as SVG.
      description: |
        Two panels of the plan plot (`GET /v1/plans/{id}/plot.svg`): left the
        plan (`<svg class="planned">`), right the run (`<svg class="executed">`):
        the features the robot measured, by correspondence index, and the
        camera path dead-reckoned from the twists it reported, in the plan's
        units.
      parameters:
        - $ref: '#/components/parameters/ExecutionId'
      responses:
        '200':
          description: The plot.
          content:
            image/svg+xml:
              schema:
                type: string
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/ExecutionNotFound'
        '503':
          $ref: '#/components/responses/DdsUnavailable'

  /healthz:
    get:
      tags: [operations]
      operationId: getHealth
      security: []
      summary: The process is alive.
      responses:
        '200':
          description: Alive.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Health'

  /readyz:
    get:
      tags: [operations]
      operationId: getReadiness
      security: []
      summary: The server can plan now.
      description: Ready when at least one planning worker process is running.
      responses:
        '200':
          description: Ready.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Ready'
              example: {status: ready, workers: 2, idle_workers: 2}
        '503':
          description: Not ready (no planning worker is running, e.g. `--workers 0`, or all are restarting).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/NotReady'
              example: {status: not_ready, workers: 0, idle_workers: 0}

  /metrics:
    get:
      tags: [operations]
      operationId: getMetrics
      security:
        - apiToken: []
      summary: Prometheus metrics.
      description: |
        The Prometheus text exposition format, version 0.0.4
        (`Content-Type: text/plain; version=0.0.4`). Families:

        | name | type | labels | what |
        | --- | --- | --- | --- |
        | `vsplan_http_requests_total` | counter | `route`, `method`, `status` | requests answered; `route` is the path template (`/v1/plans/{id}`) or `other` |
        | `vsplan_http_request_duration_seconds` | histogram | `route` | time from the request's arrival to its response, seconds |
        | `vsplan_plans_total` | counter | `status`, `method` | plans computed, by plan status and planner method |
        | `vsplan_planning_duration_seconds` | histogram | `method` | planner time (solver and certification) of one plan, seconds |
        | `vsplan_plan_store_size` | gauge | | plans stored now |
        | `vsplan_plan_store_capacity` | gauge | | `--plan-store-size` |
        | `vsplan_workers` | gauge | | planning worker processes alive |
        | `vsplan_idle_workers` | gauge | | of those, the ones waiting for a request |
        | `vsplan_worker_crashes_total` | counter | | planning workers that died on a request (answered 500 `solver_crashed`) |
        | `vsplan_worker_restarts_total` | counter | | planning workers replaced (crashed, killed at a deadline, or found dead while idle) |
        | `vsplan_worker_retries_total` | counter | | plan requests sent again to another worker because theirs died before taking them |
        | `vsplan_plan_store_bytes` | gauge | | bytes of the plans stored now |
        | `vsplan_plan_store_capacity_bytes` | gauge | | `--plan-store-bytes` |
        | `vsplan_plans_pending` | gauge | | plan requests planning or waiting for a worker |
        | `vsplan_http_connections` | gauge | | client connections open |
        | `vsplan_http_connections_accepted_total` | counter | | client connections accepted |
        | `vsplan_http_connections_refused_total` | counter | | connections refused (503) at `--max-connections` |
        | `vsplan_http_connections_evicted_total` | counter | | idle connections closed to make room for a new one |
        | `vsplan_executions_total` | counter | `state` | executions ended, by final state |
        | `vsplan_execution_feedback_age_seconds` | histogram | | time between two feedback samples of a robot in an execution |
        | `vsplan_executions_active` | gauge | | executions pending or tracking |
        | `vsplan_execution_reference_rate_hz` | gauge | | reference rate the last ended execution achieved |
        | `vsplan_execution_reference_rate_ratio` | gauge | | mean over ended executions of achieved / asked reference rate |

        `method` is `other` for a method the server does not know, and
        `none` for a request refused before its request line was read.
      responses:
        '200':
          description: The metrics.
          content:
            text/plain:
              schema:
                type: string
        '401':
          $ref: '#/components/responses/Unauthorized'

  /openapi.yaml:
    get:
      tags: [operations]
      operationId: getOpenApi
      security:
        - apiToken: []
      summary: This document.
      responses:
        '200':
          description: This OpenAPI document, as in the source tree (`api/openapi.yaml`).
          content:
            application/yaml:
              schema:
                type: string
        '401':
          $ref: '#/components/responses/Unauthorized'

components:
  securitySchemes:
    apiToken:
      type: http
      scheme: bearer
      description: |
        The server's API token, when it has one (`VSPLAN_API_TOKEN` or
        `--api-token-file`), as `Authorization: Bearer <token>`. Every route
        but `/healthz` and `/readyz` then needs it: without it, or with a
        wrong one, the answer is 401 `unauthorized` with
        `WWW-Authenticate: Bearer realm="vsplan"` (and `error="invalid_token"`
        for a wrong one). A server without a token needs none.

  parameters:
    ExecutionId:
      name: id
      in: path
      required: true
      description: The `id` of an execution returned by a `POST` that started it.
      schema:
        type: string
    PlanId:
      name: id
      in: path
      required: true
      description: The `id` of a plan returned by `POST /v1/plans`.
      schema:
        type: string

  responses:
    ExecutionStarted:
      description: The execution was created (state `pending`); it runs in the server from now on.
      headers:
        Location:
          description: '`/v1/executions/{id}`'
          required: true
          schema:
            type: string
            pattern: '^/v1/executions/[0-9a-f]{32}$'
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Execution'
    BadExecutionRequest:
      description: The execution request is not valid (`field` names the member).
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/RequestProblem'
    RobotBusy:
      description: The robot already runs an execution (`execution_id`).
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/RobotBusyProblem'
    ExecutionNotFound:
      description: No execution has this id (never created, or forgotten after 1000 newer ones).
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/ExecutionNotFoundProblem'
    DdsUnavailable:
      description: The server runs without DDS (`--dds-config none`, or DDS failed to start).
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/ServiceUnavailableProblem'
    UnsupportedMediaType:
      description: The body is not `application/json`.
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/UnsupportedMediaTypeProblem'
    PlanNotFound:
      description: No plan has this id (never created, or dropped from the store).
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/PlanNotFoundProblem'
          example:
            type: https://vsplan.dev/problems/plan_not_found
            title: Plan not found
            status: 404
            detail: no plan with id "0123456789abcdef" is stored (it never existed or was dropped from the store)
            code: plan_not_found
    BadRequest:
      description: The request is not valid HTTP/1.1.
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/BadRequestProblem'
    UriTooLong:
      description: The request line is longer than 8192 bytes.
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/UriTooLongProblem'
    Unauthorized:
      description: The route needs the server's bearer token and the request did not give it.
      headers:
        WWW-Authenticate:
          description: '`Bearer realm="vsplan"`, with `error="invalid_token"` when a wrong token was given (RFC 6750).'
          required: true
          schema:
            type: string
            pattern: '^Bearer realm="vsplan"(, error="invalid_token")?$'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/UnauthorizedProblem'
    RequestTimeout:
      description: The request head or body did not arrive in time.
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/RequestTimeoutProblem'
    LengthRequired:
      description: A request that needs a body gave neither Content-Length nor chunked transfer coding.
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/LengthRequiredProblem'
    RateLimited:
      description: The client is over its request rate.
      headers:
        Retry-After:
          description: Seconds after which a request is admitted again.
          required: true
          schema:
            type: string
            pattern: '^[0-9]+$'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/RateLimitedProblem'
    HeaderFieldsTooLarge:
      description: The request head is larger, or has more fields, than the server accepts.
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/HeaderFieldsTooLargeProblem'
    Overloaded:
      description: The server has no room for another connection.
      headers:
        Retry-After:
          description: Seconds after which to retry.
          required: true
          schema:
            type: string
            pattern: '^[0-9]+$'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/OverloadedProblem'
    NotFound:
      description: No route has this path.
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/NotFoundProblem'
    MethodNotAllowed:
      description: The path exists but not with this method.
      headers:
        Allow:
          description: The methods of this path, comma-separated (RFC 9110 §10.2.1).
          required: true
          schema:
            type: string
            pattern: '^[A-Z]+(, ?[A-Z]+)*$'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/MethodNotAllowedProblem'

  examples:
    DicePlan:
      summary: The plan of the dice request, with `--samples 3` to keep it short (the server returns 101 samples)
      value:
        id: 3f9c2a7e5b1d4c08
        camera: {cx: 338.0, cy: 250.0, fx: 430.0, fy: 275.0, height: 480, model: pinhole, width: 640}
        certificate:
          atoms: 46
          binding: {index: 0, kind: obstacle_m, lower_bound: 0.13168325638039835, required: 0.08, slack: 0.6460407047549793, value: 0.1316833080637064, w: 0.4948033024751156}
          certified: true
          method: bernstein_interval_proof
        certified: true
        features: {given: 9, kept: 9, rejected: []}
        constraints:
          image_margin_px: 5.0
          obstacles:
          - center_m: [0.21, -0.025, 0.09]
            safe_distance_m: 0.08
          workspace: []
        estimate:
          R_initial_desired:
          - [0.8668384549212229, 0.06558818478177615, -0.494256292915751]
          - [-0.045958805769489464, 0.9976004986737776, 0.051778694634690675]
          - [0.4964663948768654, -0.0221683346885102, 0.8677728295441779]
          ambiguous: false
          has_depth: true
          hypotheses:
          - R_initial_desired:
            - [0.8668384549212229, 0.06558818478177615, -0.494256292915751]
            - [-0.045958805769489464, 0.9976004986737776, 0.051778694634690675]
            - [0.4964663948768654, -0.0221683346885102, 0.8677728295441779]
            t_initial_desired: [0.4246590487158298, -0.05546750825114146, 0.16699714929356121]
            cost: 4.000000000025473
            prior_cost: 0.0
            rms_px: 0.4803994460219543
          inliers: [true, true, true, true, true, true, true, true, true]
          rejected: []
          uncertainty:
            pixel_sigma_px: 1.0
            intrinsics_relative_sigma: 0.03
            rotation_deg: 17.184171090259778
            translation_direction_deg: 7.835801317771998
            with_calibration: {rotation_deg: 17.240968847865318, translation_direction_deg: 7.932717681986802}
          linear_reprojection_rms_px: {desired: 0.5556265167915695, initial: 0.543397338480632}
          method: essential
          num_inliers: 9
          points_initial:
          - [-0.1771995236997863, -0.07178473049540644, 0.6324144092238227]
          - [-0.13480560199080163, -0.023294961584819387, 0.6328998520164505]
          - [-0.049056624014363524, -0.012574926154004863, 0.6680474158583858]
          - [-0.027217747609502102, 0.011043293880639491, 0.6781954000153338]
          - [-0.008164857925891828, 0.03653429554128532, 0.6948348213560288]
          - [0.07973690047901012, -0.07865140252562342, 0.5493635131034602]
          - [0.07998421750941831, -0.032136742606417905, 0.5504421972828097]
          - [0.11983228962260348, -0.07984722100049021, 0.5596009334422902]
          - [0.1218054676249798, -0.031237966767615595, 0.5592754905371972]
          refinement_iterations: 40
          reprojection_rms_px: {desired: 0.47866866576139583, initial: 0.48212401298276586}
          scale: metric
          t_initial_desired: [0.4246590487158298, -0.05546750825114146, 0.16699714929356121]
        image_trajectories:
        - pixels:
          - [217.5132444070271, 218.72866989412506]
          - [197.2377337509215, 241.26987017555476]
          - [160.05008504870756, 224.1248436972727]
          point: 0
        - pixels:
          - [246.39014503956957, 239.56796986443933]
          - [218.69140406247953, 259.7497351635162]
          - [177.26530059817696, 244.32081060197808]
          point: 1
        - pixels:
          - [306.5008494596581, 245.82860006268402]
          - [273.2335436196578, 264.29531339253]
          - [232.97635324776132, 249.23618414520584]
          point: 2
        - pixels:
          - [320.7697900057513, 254.7886969051201]
          - [286.79978075463305, 273.01447353628953]
          - [247.56772894886024, 260.1022557736339]
          point: 3
        - pixels:
          - [332.86408423895506, 263.59688390353824]
          - [299.91520930581123, 281.9251716940534]
          - [263.4587377847348, 271.8529521926463]
          point: 4
        - pixels:
          - [400.40883231255646, 210.5661934680453]
          - [325.7120418040217, 240.2707282479816]
          - [245.24376033025655, 220.29658752018454]
          point: 5
        - pixels:
          - [400.4816594421218, 233.9278283287477]
          - [325.2455025015382, 261.5400569713894]
          - [244.65061966515427, 245.74449490484065]
          point: 6
        - pixels:
          - [430.06681275057815, 210.51371403518766]
          - [355.39727191560223, 240.20814424752908]
          - [278.17373029795044, 220.46765390312106]
          point: 7
        - pixels:
          - [431.66925903424715, 234.88874011448232]
          - [355.7811657324547, 262.54792424788053]
          - [277.7053863370105, 247.32439163716236]
          point: 8
        margins:
          depth_m: {index: 7, lower_bound: 0.4900906007986136, required: 0.0, slack: 0.77495166721472, value: 0.4900910908897045, w: 1.0}
          image_px: {index: 0, lower_bound: 160.0499299986225, required: 5.0, side: left, slack: 0.6460413749942604, value: 160.05008504870756, w: 1.0}
          obstacle_m: {index: 0, lower_bound: 0.13168325638039835, required: 0.08, slack: 0.6460407047549793, value: 0.1316833080637064, w: 0.4948033024751156}
        method: maxmin
        metric: true
        solver: {iterations: 12, name: ipopt, solves: 1, status: solve_succeeded}
        status: certified
        timings_ms: {certification: 0.192103, estimation: 3.034216, planning: 68.995158}
        trajectory:
          coefficients:
            rotation:
            - [0.0, 0.0, 0.0, 1.0]
            - [-0.01917009455113133, -0.2564147050547214, -0.02888266178903471, -0.034053746791311665]
            - [3.1607781879113006e-05, 2.3349317205267894e-06, 1.2798829638005493e-05, 4.046274442032205e-07]
            rotation_degree: 2
            translation:
            - [0.0, 0.0, 0.0]
            - [0.5777875981690122, -0.23112821936340508, -0.272051741394548]
            - [-0.15312854945318233, 0.1756607111122636, 0.43904889068810926]
            translation_degree: 2
          parametrization: polynomial
          samples:
          - R:
            - [1.0, 0.0, 0.0]
            - [0.0, 1.0, 0.0]
            - [0.0, 0.0, 1.0]
            t: [0.0, 0.0, 0.0]
            w: 0.0
          - R:
            - [0.9661324851574273, 0.03137449973111139, -0.25613211803707087]
            - [-0.026378007647405208, 0.9993892381886135, 0.022920543303692052]
            - [0.25669480290042296, -0.01538802649482648, 0.9663700051245939]
            t: [0.2506116617212105, -0.07164893190363664, -0.026263648025246694]
            w: 0.5
          - R:
            - [0.8668384549212218, 0.06558818478177608, -0.4942562929157509]
            - [-0.04595880576948948, 0.9976004986737776, 0.0517786946346907]
            - [0.49646639487686506, -0.022168334688510146, 0.8677728295441769]
            t: [0.4246590487158298, -0.05546750825114147, 0.16699714929356124]
            w: 1.0
        virtual_trajectories:
        - point: 0
          points:
          - [-0.28020175719296025, -0.11371392765772705]
          - [-0.3273541075559965, -0.03174592663434633]
          - [-0.4138370115146336, -0.09409147746446293]
        - point: 1
          points:
          - [-0.21304617432658238, -0.037934655038402425]
          - [-0.27746185101748944, 0.035453582412786254]
          - [-0.3738016265158675, -0.020651597810988794]
        - point: 2
          points:
          - [-0.07325383846591134, -0.01516872704478539]
          - [-0.15061966600079585, 0.051982957791018095]
          - [-0.2442410389586946, -0.002777512199251491]
        - point: 3
          points:
          - [-0.04007025580057837, 0.017413443291345837]
          - [-0.11907027731480686, 0.08368899467741647]
          - [-0.21030760709567387, 0.03673547554048685]
        - point: 4
          points:
          - [-0.01194399014196498, 0.04944321419468452]
          - [-0.08856928068415992, 0.11609153343292147]
          - [-0.17335177259363999, 0.07946528070053195]
        - point: 5
          points:
          - [0.14513681933152664, -0.14339566011619892]
          - [-0.028576646967391442, -0.03537917000733966]
          - [-0.21571218527847313, -0.10801240901751075]
        - point: 6
          points:
          - [0.1453061847491204, -0.05844426062273566]
          - [-0.029661622089445984, 0.04196384353232505]
          - [-0.21709158217405986, -0.015474563982397637]
        - point: 7
          points:
          - [0.21410886686180966, -0.1435864944174994]
          - [0.04045877189674938, -0.03560674819080335]
          - [-0.13913085977220827, -0.10739034944319614]
        - point: 8
          points:
          - [0.21783548612615616, -0.05495003594733703]
          - [0.04135154821501098, 0.04562881544683829]
          - [-0.14022003177439415, -0.009729484955773221]

  schemas:
    # ------------------------------------------------------------------ basics
    Vector2:
      type: array
      items: {type: number}
      minItems: 2
      maxItems: 2
    Vector3:
      type: array
      items: {type: number}
      minItems: 3
      maxItems: 3
    MetricPoint:
      description: A point in metres, each coordinate within 1e4 m.
      type: array
      items: {type: number, minimum: -10000, maximum: 10000}
      minItems: 3
      maxItems: 3
    Vector4:
      type: array
      items: {type: number}
      minItems: 4
      maxItems: 4
    Matrix3:
      description: A 3x3 matrix as three rows of three numbers.
      type: array
      items: {$ref: '#/components/schemas/Vector3'}
      minItems: 3
      maxItems: 3
    Pixel:
      description: A pixel (u, v), u right and v down; (0, 0) is the centre of the top-left pixel. Pixels.
      $ref: '#/components/schemas/Vector2'
    PixelOrNull:
      description: A pixel, or null where the point cannot be projected (behind the camera or outside the lens's image).
      anyOf:
        - $ref: '#/components/schemas/Pixel'
        - type: 'null'
    JsonPointer:
      description: An RFC 6901 JSON Pointer into the request body (`""` is the whole document).
      type: string
      pattern: '^(/([^~/]|~[01])*)*$'

    # ----------------------------------------------------------------- request
    Camera:
      description: |
        The camera intrinsics, the unified (Mei/Geyer) model: a point p of the
        camera frame projects to (m_x, m_y) = (p_x, p_y) / (p_z + xi |p|), then
        u = fx m_x + skew m_y + cx, v = fy m_y + cy. A pinhole camera is the
        unified model with xi = 0 (and has no `xi` member).
      type: object
      additionalProperties: false
      required: [model, fx, fy, cx, cy, width, height]
      properties:
        model:
          description: '`pinhole` (xi = 0; `xi` must be absent) or `unified` (`xi` required).'
          enum: [pinhole, unified]
        fx: {type: number, exclusiveMinimum: 0, description: 'Focal length along u, pixels.'}
        fy: {type: number, exclusiveMinimum: 0, description: 'Focal length along v, pixels.'}
        cx: {type: number, description: 'Principal point u, pixels.'}
        cy: {type: number, description: 'Principal point v, pixels.'}
        skew: {type: number, default: 0, description: 'Skew, pixels (u gets skew times m_y). Written only when nonzero.'}
        xi:
          type: number
          minimum: 0
          description: Mirror parameter of the unified model (0 pinhole, 0 < xi < 1 fisheye, 1 parabolic, > 1 both sheets), dimensionless.
        width: {type: integer, minimum: 1, maximum: 2147483647, description: 'Image width, pixels.'}
        height: {type: integer, minimum: 1, maximum: 2147483647, description: 'Image height, pixels.'}
        dead_zone_radius_px:
          type: number
          minimum: 0
          description: Radius of a disk around the principal point that features must avoid (e.g. a catadioptric camera's own reflection), pixels. Written only when positive.
      if:
        properties: {model: {const: unified}}
        required: [model]
      then:
        required: [xi]
      else:
        not: {required: [xi]}

    Correspondence:
      description: One target point seen in both views.
      type: object
      additionalProperties: false
      required: [initial, desired]
      properties:
        initial: {$ref: '#/components/schemas/Pixel', description: 'The point''s pixel in the initial view.'}
        desired: {$ref: '#/components/schemas/Pixel', description: 'The point''s pixel in the desired (recorded) view.'}

    Scale:
      description: What fixes the metric scale of a two-view estimate.
      type: object
      additionalProperties: false
      required: [distance_m]
      properties:
        distance_m: {type: number, exclusiveMinimum: 0, maximum: 10000, description: 'Distance between the two camera centres, |t_initial_desired|, metres.'}

    Obstacle:
      description: A sphere the camera centre must stay out of, |t(w) - center_m| >= safe_distance_m (Shen–Chesi (26)–(28)).
      type: object
      additionalProperties: false
      required: [center_m, safe_distance_m]
      properties:
        center_m: {$ref: '#/components/schemas/MetricPoint', description: 'Centre, initial camera frame, metres.'}
        safe_distance_m: {type: number, exclusiveMinimum: 0, maximum: 10000, description: 'Smallest allowed distance of the camera centre, metres.'}

    HalfSpace:
      description: A half-space the camera centre must stay in, normal · t(w) >= offset_m (Chesi (31)).
      type: object
      additionalProperties: false
      required: [normal, offset_m]
      properties:
        normal: {$ref: '#/components/schemas/Vector3', description: 'Normal, initial camera frame, nonzero (any length; 400 invalid_value when zero).'}
        offset_m: {type: number, description: 'Offset, metres times |normal|; |offset_m| / |normal| at most 1e4 m (else 400 invalid_constraint).'}

    Constraints:
      description: What the path must respect for every w in [0, 1]; every member optional.
      type: object
      additionalProperties: false
      properties:
        image_margin_px:
          type: number
          minimum: 0
          default: 0
          description: |
            Every feature stays this far inside the pixel-centre rectangle
            [0, width - 1] x [0, height - 1], pixels. It must leave some of
            the image (2 margin < min(width, height) - 1), else 400
            invalid_constraint.
        min_depth_m:
          type: number
          minimum: 0
          maximum: 10000
          description: Every feature stays at least this far in front of the camera along its optical axis, metres (needs a metric scale, else 422 scale_required). Absent, depth > 0 only.
        obstacles:
          type: array
          items: {$ref: '#/components/schemas/Obstacle'}
          maxItems: 64
          description: Needs a metric scale (else 422 scale_required) when not empty.
        workspace:
          type: array
          items: {$ref: '#/components/schemas/HalfSpace'}
          maxItems: 64
          description: Needs a metric scale (else 422 scale_required) when not empty.
        max_linear_speed_mps: {type: number, exclusiveMinimum: 0, description: 'Robot speed limit of the camera centre (PBVS bounds), metres per second.'}
        max_angular_speed_radps: {type: number, exclusiveMinimum: 0, description: 'Robot angular speed limit (PBVS bounds), radians per second.'}

    Planner:
      description: How to plan; every member optional (absent = the default).
      type: object
      additionalProperties: false
      properties:
        method:
          description: |
            `maxmin` (Ipopt, max–min of the normalized slacks), `sos` (CSDP,
            sum-of-squares certificates; pinhole cameras without a dead zone
            only, else 422 method_unsupported) or `pbvs` (Wang's convex QP
            over a receding horizon; needs a metric pose and a pinhole camera,
            else 422 method_unsupported).
          enum: [maxmin, sos, pbvs]
          default: maxmin
        rotation_degree:
          type: integer
          minimum: 1
          maximum: 4
          default: 2
          description: Degree sigma of the Euler-parameter polynomial r(w).
        translation_degree: {type: integer, minimum: 1, maximum: 4, default: 2, description: 'Degree tau of the translation polynomial t(w).'}
        objective:
          description: '`feasible` stops at the first path that keeps every margin; `max_margin` maximizes the smallest normalized slack.'
          enum: [feasible, max_margin]
          default: max_margin
        time_limit_ms: {type: number, exclusiveMinimum: 0, default: 1000, description: 'Wall-clock budget of estimation and planning together, milliseconds, at most the server''s `--max-plan-time-ms` (default 2000); 422 time_limit when it runs out uncertified. Maxmin stops before an Ipopt iteration that would end past it, so the answer comes within about 20 % of it from 500 ms up; below, one iteration at the largest requests (~0.1-0.2 s) is the granularity.'}
        sample_period_s: {type: number, minimum: 0.0001, maximum: 60, default: 0.02, description: 'PBVS: the sample period Ts of Wang (20), seconds.'}
        horizon_steps: {type: integer, minimum: 1, maximum: 1000, default: 50, description: 'PBVS: the horizon N of Wang (24), steps.'}

    PlanRequest:
      description: |
        What the user observed (camera, correspondences, optionally a target
        model or the distance between the cameras) and what the plan must
        respect. Beyond the schema the server checks: every pixel inside its
        image ([-0.5, width - 0.5] x [-0.5, height - 0.5], 400
        pixel_out_of_image) and back-projectable (400
        pixel_not_back_projectable), no correspondence twice (400
        duplicate_correspondence), `target_model` as long as `correspondences`
        (400 target_model_size_mismatch) and not degenerate (400
        invalid_target_model).
      type: object
      additionalProperties: false
      required: [camera, correspondences]
      properties:
        camera: {$ref: '#/components/schemas/Camera'}
        correspondences:
          description: |
            At least 4 (a planar target, a pure rotation or a known target
            model; 8 for a general scene, else 422 too_few_correspondences
            when 4–7 points fit neither a plane nor a rotation), at most 128
            (400 out_of_range at `/correspondences`, before any is read: a
            plan's time, size and memory grow with them, about 17 kB of plan
            each, and no target needs as many). Fewer than 4 is a 400
            too_few_correspondences.
          type: array
          items: {$ref: '#/components/schemas/Correspondence'}
          minItems: 4
          maxItems: 128
        target_model:
          description: The target's points in the desired camera frame, metres, in correspondence order (PnP; fixes the metric scale).
          type: array
          items: {$ref: '#/components/schemas/MetricPoint'}
          maxItems: 128
        scale: {$ref: '#/components/schemas/Scale'}
        pose_prior: {$ref: '#/components/schemas/PosePrior'}
        measurement_noise: {$ref: '#/components/schemas/MeasurementNoise'}
        constraints: {$ref: '#/components/schemas/Constraints'}
        planner: {$ref: '#/components/schemas/Planner'}

    PosePrior:
      description: |
        What the requester knows of the relative pose, e.g. an eye-in-hand
        robot's kinematics when it recorded the desired view (same frames as
        the estimate: p_initial = R p_desired + t). A Gaussian prior: the
        rotation vector of R_prior^T R with sigma `rotation_sigma_deg` per
        component, each component of t with sigma `translation_sigma_m`.
        Without a known scale only the direction of t is compared, at the
        angular sigma translation_sigma_m / |t| (ignored beyond 1 rad). It
        chooses among hypotheses the pixels cannot separate (the two-fold
        ambiguity of a plane) and is a weak term in the joint refinement; it
        never sets the scale. The estimate's `pose_prior` says how it was
        used. Beyond the schema: R orthonormal to 1e-6 with determinant +1
        (400 invalid_pose_prior, `field` /pose_prior/R_initial_desired).
      type: object
      additionalProperties: false
      required: [R_initial_desired, t_initial_desired, rotation_sigma_deg, translation_sigma_m]
      properties:
        R_initial_desired: {$ref: '#/components/schemas/Matrix3'}
        t_initial_desired: {$ref: '#/components/schemas/Vector3', description: 'Metres.'}
        rotation_sigma_deg: {type: number, exclusiveMinimum: 0}
        translation_sigma_m: {type: number, exclusiveMinimum: 0}

    MeasurementNoise:
      description: |
        The errors of the measurements. The inlier test (chi-square, 4 dof,
        tail 1e-4) uses a covariance of the pixel noise plus the part of the
        calibration error the refinement cannot absorb, so it scales with
        both; the reported uncertainty is at this noise. Absent: 1 px and 3 %.
      type: object
      additionalProperties: false
      required: [pixel_sigma_px]
      properties:
        pixel_sigma_px: {type: number, exclusiveMinimum: 0, description: 'Standard deviation of each pixel coordinate, both views.'}
        intrinsics_relative_sigma:
          type: number
          minimum: 0
          exclusiveMaximum: 0.5
          default: 0.03
          description: 'Standard deviation of the relative calibration error: fx, fy, xi relative to themselves, cx, cy relative to fx, fy.'

    # -------------------------------------------------------------------- plan
    PlannedConstraints:
      description: The constraints as planned (defaults filled in, workspace normals made unit).
      type: object
      additionalProperties: false
      required: [image_margin_px, obstacles, workspace]
      properties:
        image_margin_px: {type: number, minimum: 0, description: 'Pixels.'}
        min_depth_m: {type: number, minimum: 0, description: 'Metres.'}
        obstacles:
          type: array
          items: {$ref: '#/components/schemas/Obstacle'}
        workspace:
          description: Half-spaces with unit normals (initial camera frame); offset_m in metres.
          type: array
          items: {$ref: '#/components/schemas/HalfSpace'}
        max_linear_speed_mps: {type: number, exclusiveMinimum: 0, description: 'Metres per second.'}
        max_angular_speed_radps: {type: number, exclusiveMinimum: 0, description: 'Radians per second.'}

    PerView:
      description: One value per view, pixels.
      type: object
      additionalProperties: false
      required: [initial, desired]
      properties:
        initial: {type: number, minimum: 0}
        desired: {type: number, minimum: 0}

    Estimate:
      description: |
        The relative pose and structure estimated from the correspondences:
        p_initial = R_initial_desired p_desired + t_initial_desired.
      type: object
      additionalProperties: false
      required: [method, R_initial_desired, t_initial_desired, scale, has_depth, points_initial, inliers, num_inliers,
                 rejected, reprojection_rms_px, linear_reprojection_rms_px, refinement_iterations, ambiguous, hypotheses]
      properties:
        method:
          description: |
            The model chosen: for two views the simplest of pure rotation,
            plane, general structure that the richer ones do not reject by a
            likelihood-ratio test (1 % level) after refinement from every
            hypothesis; `pnp` with a target model.
          enum: [essential, homography, pure_rotation, pnp]
        R_initial_desired: {$ref: '#/components/schemas/Matrix3', description: 'Rotation of the desired camera in the initial camera frame (rows).'}
        t_initial_desired: {$ref: '#/components/schemas/Vector3', description: 'Desired camera centre in the initial camera frame: unit norm when scale is unit, metres when metric, zero for a pure rotation.'}
        scale: {enum: [unit, metric], description: 'Whether lengths are metres (metric) or units of |t_initial_desired|.'}
        has_depth: {type: boolean, description: 'False for a pure rotation (points_initial are then unit bearings).'}
        points_initial:
          description: The target points in the initial camera frame, units of t (metres when metric), one per correspondence.
          type: array
          items: {$ref: '#/components/schemas/Vector3'}
        inliers:
          description: One per correspondence; outliers are left out of planning.
          type: array
          items: {type: boolean}
        num_inliers: {type: integer, minimum: 0}
        rejected:
          description: The correspondences rejected as outliers (indices; the false entries of `inliers`). The plan does not keep them.
          type: array
          items: {type: integer, minimum: 0}
        reprojection_rms_px: {$ref: '#/components/schemas/PerView', description: 'Reprojection RMS over the inliers after refinement, pixels.'}
        linear_reprojection_rms_px: {$ref: '#/components/schemas/PerView', description: 'Reprojection RMS before refinement, pixels.'}
        refinement_iterations: {type: integer, minimum: 0}
        ambiguous:
          description: |
            True when another pose fits the pixels (and the prior, when given)
            about as well as the chosen one (likelihood ratio below 100) —
            typically the two-fold ambiguity of a plane. A plan for an
            ambiguous estimate is never certified (status `ambiguous`).
          type: boolean
        alternative:
          description: When ambiguous, the next hypothesis (hypotheses[1]).
          type: object
          additionalProperties: false
          required: [R_initial_desired, t_initial_desired]
          properties:
            R_initial_desired: {$ref: '#/components/schemas/Matrix3'}
            t_initial_desired: {$ref: '#/components/schemas/Vector3'}
        hypotheses:
          description: The chosen pose first, then every other the data do not reject (when ambiguous) or the prior rejected.
          type: array
          items: {$ref: '#/components/schemas/PoseHypothesis'}
        uncertainty: {$ref: '#/components/schemas/PoseUncertainty'}
        pose_prior: {$ref: '#/components/schemas/PriorUse'}

    PoseHypothesis:
      type: object
      additionalProperties: false
      required: [R_initial_desired, t_initial_desired, cost, prior_cost, rms_px]
      properties:
        R_initial_desired: {$ref: '#/components/schemas/Matrix3'}
        t_initial_desired: {$ref: '#/components/schemas/Vector3'}
        cost: {type: number, description: '-2 log likelihood up to a constant (residuals normalized by their covariance), prior included.'}
        prior_cost: {type: number, minimum: 0, description: 'The prior''s share of cost (0 without a prior).'}
        rms_px: {type: number, minimum: 0, description: 'Reprojection RMS over its inliers, both views.'}

    PoseUncertainty:
      description: |
        1-sigma uncertainty of the chosen pose (RMS error angle, degrees) from
        the refinement's information matrix with the points marginalized, at
        `pixel_sigma_px`; `with_calibration` adds the declared calibration
        uncertainty to first order. Absent when the information is singular.
      type: object
      additionalProperties: false
      required: [pixel_sigma_px, intrinsics_relative_sigma, rotation_deg, translation_direction_deg]
      properties:
        pixel_sigma_px: {type: number, exclusiveMinimum: 0}
        intrinsics_relative_sigma: {type: number, minimum: 0}
        rotation_deg: {type: number, minimum: 0}
        translation_direction_deg: {type: [number, 'null'], minimum: 0, description: 'Null for a pure rotation.'}
        with_calibration:
          type: object
          additionalProperties: false
          required: [rotation_deg, translation_direction_deg]
          properties:
            rotation_deg: {type: number, minimum: 0}
            translation_direction_deg: {type: [number, 'null'], minimum: 0}

    PriorUse:
      description: How the request's pose_prior was used (present only when one was given).
      type: object
      additionalProperties: false
      required: [in_refinement, direction_used, resolved_ambiguity, consistent, rotation_deviation_deg,
                 translation_direction_deviation_deg]
      properties:
        in_refinement: {type: boolean, description: 'A weak prior term in the joint refinement.'}
        direction_used: {type: boolean, description: 'The prior''s translation direction took part.'}
        resolved_ambiguity: {type: boolean, description: 'It chose among hypotheses the pixels could not separate.'}
        consistent: {type: boolean, description: 'The chosen pose lies within the prior''s 3 sigma; false: the pixels overruled the prior.'}
        rotation_deviation_deg: {type: number, minimum: 0}
        translation_direction_deviation_deg: {type: [number, 'null'], minimum: 0}

    FeatureCounts:
      description: The correspondences given, those the plan keeps, and those rejected as outliers (not planned).
      type: object
      additionalProperties: false
      required: [given, kept, rejected]
      properties:
        given: {type: integer, minimum: 0}
        kept: {type: integer, minimum: 0}
        rejected:
          type: array
          items: {type: integer, minimum: 0}

    PolynomialPath:
      description: |
        r(w) = sum_i rotation[i] w^i, Euler parameters (r1, r2, r3, r4) =
        (sin(theta/2) u, cos(theta/2)), vector part first, scalar last
        (Chesi (21)), not normalized: R(w) = E(r(w)) / |r(w)|^2 (Chesi (17));
        t(w) = sum_i translation[i] w^i (Chesi (16)), initial camera frame,
        metres (units of |t_initial_desired| when not metric). Lowest degree
        first, so rotation has rotation_degree + 1 rows.
      type: object
      additionalProperties: false
      required: [rotation_degree, translation_degree, rotation, translation]
      properties:
        rotation_degree: {type: integer, minimum: 1, maximum: 4}
        translation_degree: {type: integer, minimum: 1, maximum: 4}
        rotation:
          type: array
          items: {$ref: '#/components/schemas/Vector4'}
          minItems: 2
          maxItems: 5
        translation:
          type: array
          items: {$ref: '#/components/schemas/Vector3'}
          minItems: 2
          maxItems: 5

    SampledMotion:
      description: 'PBVS (Wang (20)): the camera-frame twist (linear_velocity_camera_mps, angular_velocity_camera_radps) is held constant over each sample period, step k on [k Ts, (k + 1) Ts).'
      type: object
      additionalProperties: false
      required: [sample_period_s, linear_velocity_camera_mps, linear_velocity_initial_mps, angular_velocity_camera_radps]
      properties:
        sample_period_s: {type: number, exclusiveMinimum: 0, description: 'Ts, seconds.'}
        linear_velocity_camera_mps:
          description: Camera-centre velocity per step in the moving camera frame (the held quantity), metres per second.
          type: array
          items: {$ref: '#/components/schemas/Vector3'}
          minItems: 1
        linear_velocity_initial_mps:
          description: The same velocity in the initial camera frame at the start of each step (it turns with the camera during the step), metres per second.
          type: array
          items: {$ref: '#/components/schemas/Vector3'}
          minItems: 1
        angular_velocity_camera_radps:
          description: Angular velocity per step, current camera frame, radians per second.
          type: array
          items: {$ref: '#/components/schemas/Vector3'}
          minItems: 1

    PoseSample:
      description: T_initial_camera(w), the camera at w in the initial camera frame.
      type: object
      additionalProperties: false
      required: [w, R, t]
      properties:
        w: {type: number, minimum: 0, maximum: 1, description: 'Path parameter.'}
        R: {$ref: '#/components/schemas/Matrix3', description: 'R_initial_camera(w) (rows).'}
        t: {$ref: '#/components/schemas/Vector3', description: 't_initial_camera(w), metres (units of |t_initial_desired| when not metric).'}

    Trajectory:
      type: object
      additionalProperties: false
      required: [parametrization, samples]
      properties:
        parametrization:
          description: '`polynomial` (maxmin, sos: `coefficients` given) or `sampled_motion` (pbvs: `motion` given).'
          enum: [polynomial, sampled_motion]
        coefficients: {$ref: '#/components/schemas/PolynomialPath'}
        motion: {$ref: '#/components/schemas/SampledMotion'}
        samples:
          description: N poses at w = k / (N - 1), k = 0 .. N - 1 (N = 101).
          type: array
          items: {$ref: '#/components/schemas/PoseSample'}
          minItems: 2
      if:
        properties: {parametrization: {const: polynomial}}
      then:
        required: [coefficients]
        not: {required: [motion]}
      else:
        required: [motion]
        not: {required: [coefficients]}

    ImageTrajectory:
      description: One inlier feature's pixel along the path, aligned with trajectory.samples (Chesi (28)'s corrected trajectory through the real lens).
      type: object
      additionalProperties: false
      required: [point, pixels]
      properties:
        point: {type: integer, minimum: 0, description: 'Index of the correspondence.'}
        pixels:
          type: array
          items: {$ref: '#/components/schemas/PixelOrNull'}
          minItems: 2

    VirtualTrajectory:
      description: One inlier feature on the virtual plane of the unified model (Shen–Chesi (40)), dimensionless, aligned with trajectory.samples.
      type: object
      additionalProperties: false
      required: [point, points]
      properties:
        point: {type: integer, minimum: 0, description: 'Index of the correspondence.'}
        points:
          type: array
          items:
            anyOf:
              - $ref: '#/components/schemas/Vector2'
              - type: 'null'
          minItems: 2

    ConstraintKind:
      description: |
        A constraint kind, named with its unit: `image_px` (distance of a
        feature inside the margin rectangle, pixels), `depth_m` (depth along
        the optical axis), `dead_zone_px` (distance outside the dead zone,
        pixels), `obstacle_m` (distance of the camera centre to an obstacle
        centre), `workspace_m` (normal · t - offset); `_m` kinds are in units
        of |t_initial_desired| when the plan is not metric.
      enum: [image_px, depth_m, dead_zone_px, obstacle_m, workspace_m]

    Margin:
      description: |
        The minimum of one constraint over the whole path w in [0, 1], not
        sampled: a certified lower bound (a theorem about the plan's double
        coefficients and the request's numbers, from interval arithmetic) and
        the smallest value found with where it is reached;
        lower_bound <= minimum <= value, and value - lower_bound is at most
        1e-9 of the kind's reference size or 1e-6 of |value - required|, whichever is larger.
      type: object
      additionalProperties: false
      required: [value, lower_bound, required, slack, w, index]
      properties:
        value: {type: number, description: 'The smallest value found over w in [0, 1] (reached at w), in the kind''s unit.'}
        lower_bound: {type: [number, 'null'], description: 'Certified lower bound of the minimum, in the kind''s unit; null when none exists (an image or dead-zone atom of a feature not certainly in front of the camera).'}
        required: {type: number, description: 'What the constraint requires, in the kind''s unit.'}
        slack: {type: [number, 'null'], description: '(lower_bound - required) / reference, dimensionless; >= 0 when the constraint is certified (null with lower_bound).'}
        w: {type: number, minimum: 0, maximum: 1, description: 'Where value is reached.'}
        index: {type: integer, minimum: 0, description: 'The correspondence (image, depth, dead zone), the obstacle or the half-space.'}

    ImageMargin:
      description: A Margin of kind image_px, with the image side it is nearest to.
      type: object
      additionalProperties: false
      required: [value, lower_bound, required, slack, w, index, side]
      properties:
        value: {type: number}
        lower_bound: {type: [number, 'null']}
        required: {type: number}
        slack: {type: [number, 'null']}
        w: {type: number, minimum: 0, maximum: 1}
        index: {type: integer, minimum: 0}
        side: {enum: [left, right, top, bottom]}

    Margins:
      description: The smallest certified minimum of each kind present in the plan.
      type: object
      additionalProperties: false
      properties:
        image_px: {$ref: '#/components/schemas/ImageMargin'}
        depth_m: {$ref: '#/components/schemas/Margin'}
        dead_zone_px: {$ref: '#/components/schemas/Margin'}
        obstacle_m: {$ref: '#/components/schemas/Margin'}
        workspace_m: {$ref: '#/components/schemas/Margin'}

    BindingConstraint:
      description: The constraint with the smallest certified normalized slack over the path (a Margin with its kind; `side` for image_px only).
      type: object
      additionalProperties: false
      required: [kind, value, lower_bound, required, slack, w, index]
      properties:
        kind: {$ref: '#/components/schemas/ConstraintKind'}
        value: {type: number}
        lower_bound: {type: [number, 'null']}
        required: {type: number}
        slack: {type: [number, 'null']}
        w: {type: number, minimum: 0, maximum: 1}
        index: {type: integer, minimum: 0}
        side: {enum: [left, right, top, bottom]}
      if:
        properties: {kind: {const: image_px}}
      then:
        required: [side]
      else:
        not: {required: [side]}

    BindingOrNull:
      anyOf:
        - $ref: '#/components/schemas/BindingConstraint'
        - type: 'null'

    Certificate:
      description: "Planner-independent: a certified lower bound of every constraint's minimum over the continuous path."
      type: object
      additionalProperties: false
      required: [certified, method, atoms, binding]
      properties:
        certified: {const: true, description: 'Every constraint holds for every w in [0, 1] (always true in a stored plan).'}
        method:
          description: |
            `bernstein_interval_proof` (polynomial paths: each constraint compared with a level is a
            polynomial, or a polynomial plus a polynomial times a square root for the unified lens,
            built in interval arithmetic from the path's coefficients and proven nonnegative by
            Bernstein subdivision, with interval branch and bound on the constraint itself where
            that cannot decide) or `lipschitz_subdivision` (PBVS sampled motions: rigorous
            derivative bounds between samples, the rounding of the computed values covered by an
            allowance of 1e-12 of the reference size).
          enum: [bernstein_interval_proof, lipschitz_subdivision]
        atoms: {type: integer, minimum: 1, description: 'Number of constraint atoms certified.'}
        binding: {$ref: '#/components/schemas/BindingOrNull'}
        sos:
          description: 'sos only: the numerical quality of the SOS certificates.'
          type: object
          additionalProperties: false
          required: [min_gram_eigenvalue, max_residual]
          properties:
            min_gram_eigenvalue: {type: number, description: 'Smallest eigenvalue of any Gram matrix.'}
            max_residual: {type: number, minimum: 0, description: 'Largest coefficient-matching residual of the SOS identities.'}

    Solver:
      type: object
      additionalProperties: false
      required: [name, status, iterations, solves]
      properties:
        name: {enum: [ipopt, csdp, pbvs-qp], description: 'The numerical back end.'}
        status: {type: string, description: 'The back end''s own status word (e.g. solve_succeeded); informative, not stable.'}
        iterations: {type: integer, minimum: 0, description: 'Solver iterations, summed over solves.'}
        solves: {type: integer, minimum: 0, description: 'Solver calls (active-set rounds, bisection steps, horizons).'}

    Timings:
      description: Wall-clock times, milliseconds.
      type: object
      additionalProperties: false
      required: [estimation, planning, certification]
      properties:
        estimation: {type: number, minimum: 0}
        planning: {type: number, minimum: 0}
        certification: {type: number, minimum: 0}

    Plan:
      description: |
        A certified plan (the format of api/include/vsplan/api/plan_codec.h
        and `vsplan plan`) plus its `id`. Poses are T_initial_camera(w) in the
        initial camera frame; lengths in metres when `metric`, else in units
        of |t_initial_desired|. A plan that is not certified is never
        returned as a plan: it is a 422 problem.
      type: object
      additionalProperties: false
      required: [id, status, certified, features, method, metric, camera, constraints, estimate, trajectory,
                 image_trajectories, virtual_trajectories, margins, certificate, solver, timings_ms]
      properties:
        id:
          description: The plan's id in the store (URL-safe).
          type: string
          pattern: '^[A-Za-z0-9_-]{1,64}$'
        status: {const: certified, description: 'The plan status; the others (infeasible, time_limit, solver_failed, ambiguous) are 422 problems.'}
        certified: {const: true}
        features: {$ref: '#/components/schemas/FeatureCounts', description: 'When kept < given the plan covers only the kept features (`vsplan plan` exits 8).'}
        method:
          enum: [maxmin, sos, pbvs, probe]
          description: >-
            The planner used; `probe` for the probe an execution plans itself
            (a straight line certified under every hypothesis of an ambiguous
            estimate, docs/closed_loop.md), never for POST /v1/plans.
        metric: {type: boolean, description: 'Whether lengths are metres.'}
        revision: {$ref: '#/components/schemas/RevisionSummary'}
        camera: {$ref: '#/components/schemas/Camera', description: 'The intrinsics planned with (request format).'}
        constraints: {$ref: '#/components/schemas/PlannedConstraints'}
        estimate: {$ref: '#/components/schemas/Estimate'}
        trajectory: {$ref: '#/components/schemas/Trajectory'}
        image_trajectories:
          type: array
          items: {$ref: '#/components/schemas/ImageTrajectory'}
          minItems: 1
        virtual_trajectories:
          type: array
          items: {$ref: '#/components/schemas/VirtualTrajectory'}
          minItems: 1
        margins:
          $ref: '#/components/schemas/Margins'
          required: [image_px, depth_m]
        certificate: {$ref: '#/components/schemas/Certificate'}
        solver: {$ref: '#/components/schemas/Solver'}
        timings_ms: {$ref: '#/components/schemas/Timings'}

    # -------------------------------------------------------------- operations
    Health:
      type: object
      additionalProperties: false
      required: [status]
      properties:
        status: {const: ok}
    Ready:
      type: object
      additionalProperties: false
      required: [status, workers, idle_workers]
      properties:
        status: {const: ready}
        workers: {type: integer, minimum: 1, description: 'Planning worker processes running.'}
        idle_workers: {type: integer, minimum: 0, description: 'Of those, the ones not planning now (<= workers).'}
    NotReady:
      type: object
      additionalProperties: false
      required: [status, workers, idle_workers]
      properties:
        status: {const: not_ready}
        workers: {type: integer, minimum: 0}
        idle_workers: {type: integer, minimum: 0}

    # ---------------------------------------------------------------- problems
    ErrorCode:
      description: |
        Every error code, with its HTTP status. Request validation (400, on
        `POST /v1/plans`): `invalid_json` (not JSON, NaN/Infinity, a duplicate
        key), `unknown_field`, `missing_field`, `wrong_type` (including 640.5
        for an integer), `out_of_range` (a value or an array size),
        `non_finite` (a number beyond the double range such as 1e400),
        `invalid_value` (an unknown enum name, a zero normal, xi on a
        pinhole), `invalid_camera`, `too_few_correspondences` (fewer than 4),
        `non_finite_pixel`, `pixel_out_of_image`, `pixel_not_back_projectable`,
        `duplicate_correspondence`, `target_model_size_mismatch`,
        `invalid_target_model`, `invalid_scale`, `invalid_constraint` (e.g. an
        image margin that leaves no image), `invalid_planner_options` (e.g.
        a degree outside 1..4), `invalid_pose_prior` (R not a rotation),
        `invalid_measurement_noise`. Query parameters (400):
        `invalid_parameter`. Not planned (422): `no_solution_in_front`,
        `too_few_inliers`, `degenerate_geometry`, `too_few_correspondences`
        (4–7 points that fit neither a plane nor a rotation),
        `scale_required`, `method_unsupported`, `probe_not_separating` (no
        probe certified under every hypothesis of an ambiguous estimate
        tells them apart, or the robot's views did not; a closed-loop
        execution's first revision), and,
        for a plan computed but not certified, its status `infeasible`,
        `time_limit`, `solver_failed` or `ambiguous` (the estimate admits
        several poses). Routes: `not_found` (404), `plan_not_found` (404),
        `method_not_allowed` (405). Transport: `bad_request` (400, not
        HTTP/1.1), `unauthorized` (401, the bearer token is missing or
        wrong), `request_timeout` (408), `length_required` (411),
        `payload_too_large` (413), `uri_too_long` (414),
        `unsupported_media_type` (415), `rate_limited` (429),
        `header_fields_too_large` (431). Server: `solver_crashed` (500, a
        planning worker died), `internal_error` (500, a bug),
        `deadline_exceeded` (503, the request timeout ran out), `not_ready`
        (503, no planning worker), `overloaded` (503, no room for another
        connection or plan request) and `out_of_memory` (507, the plan needs
        more memory than a worker may use).
        Executions: `execution_not_found` (404), `robot_busy` (409),
        `not_replannable` (409), `plan_not_certified` and `plan_not_trackable` (422),
        `dds_unavailable` (503, the server runs without DDS).
      enum: [invalid_json, unknown_field, missing_field, wrong_type, out_of_range, non_finite, invalid_value,
             invalid_camera, too_few_correspondences, non_finite_pixel, pixel_out_of_image, pixel_not_back_projectable,
             duplicate_correspondence, target_model_size_mismatch, invalid_target_model, invalid_scale,
             invalid_constraint, invalid_planner_options, invalid_pose_prior, invalid_measurement_noise, invalid_parameter,
             no_solution_in_front, too_few_inliers, degenerate_geometry, scale_required, method_unsupported,
             probe_not_separating, infeasible, time_limit, solver_failed, ambiguous,
             bad_request, uri_too_long, not_found, plan_not_found, method_not_allowed, payload_too_large, unsupported_media_type,
             unauthorized, request_timeout, length_required, rate_limited, header_fields_too_large,
             solver_crashed, internal_error, deadline_exceeded, not_ready, overloaded, out_of_memory,
             execution_not_found, robot_busy, not_replannable, plan_not_certified, plan_not_trackable, dds_unavailable]

    RequestErrorCode:
      description: The codes of a 400 on `POST /v1/plans` (see ErrorCode).
      enum: [invalid_json, unknown_field, missing_field, wrong_type, out_of_range, non_finite, invalid_value,
             invalid_camera, too_few_correspondences, non_finite_pixel, pixel_out_of_image, pixel_not_back_projectable,
             duplicate_correspondence, target_model_size_mismatch, invalid_target_model, invalid_scale,
             invalid_constraint, invalid_planner_options, invalid_pose_prior, invalid_measurement_noise]

    ProblemType:
      description: 'https://vsplan.dev/problems/ followed by the code.'
      type: string
      pattern: '^https://vsplan\.dev/problems/[a-z][a-z0-9_]*$'
    ProblemTitle:
      description: A short, human-readable summary of the code (the same for every occurrence of the code).
      type: string
      minLength: 1
    ProblemDetail:
      description: What went wrong with this request, for a person.
      type: string
      minLength: 1

    FieldViolation:
      description: One violation of the request format.
      type: object
      additionalProperties: false
      required: [code, field, message]
      properties:
        code: {$ref: '#/components/schemas/RequestErrorCode'}
        field: {$ref: '#/components/schemas/JsonPointer'}
        message: {type: string, minLength: 1, description: 'Names the field, e.g. "/camera/fx must be > 0, got -3".'}

    RequestProblem:
      description: The request is not valid; `errors` lists the violations (the first 64 found), the first repeated in `code` and `field`.
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code, errors]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 400}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code: {$ref: '#/components/schemas/RequestErrorCode'}
        field: {$ref: '#/components/schemas/JsonPointer'}
        errors:
          type: array
          items: {$ref: '#/components/schemas/FieldViolation'}
          minItems: 1
          maxItems: 64

    ParameterProblem:
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code, field]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 400}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code: {const: invalid_parameter}
        field: {description: '`/` followed by the query parameter''s name, e.g. `/view`.', $ref: '#/components/schemas/JsonPointer'}

    UnplannableProblem:
      description: |
        The request is valid but no certified plan can be given. For
        `infeasible`, `time_limit`, `solver_failed` and `ambiguous` a plan was
        computed (`ambiguous`: for the best of several poses the pixels allow,
        listed in `hypotheses`; resolve it with a pose_prior or a target_model,
        or on the robot with a closed-loop execution, `resolve`):
        `plan_status` repeats the code (`status` stays the HTTP status, as
        RFC 9457 wants), `method` is the planner that computed it, `margins`
        is the plan's margins
        object (`{}` when the planner produced no path) and `binding` the
        plan's certificate.binding (null when there is none); for the other
        codes these three members are absent.
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 422}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code:
          enum: [no_solution_in_front, too_few_inliers, degenerate_geometry, too_few_correspondences, scale_required,
                 method_unsupported, probe_not_separating, infeasible, time_limit, solver_failed, ambiguous]
        field: {$ref: '#/components/schemas/JsonPointer'}
        plan_status: {enum: [infeasible, time_limit, solver_failed, ambiguous], description: 'The computed plan''s status (equals code).'}
        features: {$ref: '#/components/schemas/FeatureCounts'}
        hypotheses:
          description: '`ambiguous` only: every pose hypothesis, the planned one first.'
          type: array
          items: {$ref: '#/components/schemas/PoseHypothesis'}
        method: {enum: [maxmin, sos, pbvs], description: 'The planner that computed the plan.'}
        margins: {$ref: '#/components/schemas/Margins'}
        binding: {$ref: '#/components/schemas/BindingOrNull'}
        resolve:
          description: >-
            `ambiguous` only: the call that resolves it on the robot, a
            closed-loop execution of the same request (`POST /v1/executions`
            with `{"robot_id", "request"}`), which probes under every
            hypothesis before it plans.
          type: object
          additionalProperties: false
          required: [method, path, body]
          properties:
            method: {const: POST}
            path: {const: /v1/executions}
            body: {type: object}
      if:
        properties: {code: {enum: [infeasible, time_limit, solver_failed, ambiguous]}}
        required: [code]
      then:
        required: [plan_status, method, margins, binding, features]
      else:
        not:
          anyOf:
            - required: [plan_status]
            - required: [method]
            - required: [margins]
            - required: [binding]
            - required: [features]

    ExecutionRequest:
      type: object
      additionalProperties: false
      required: [robot_id]
      properties:
        robot_id:
          type: string
          pattern: '^[A-Za-z0-9_.-]{1,128}$'
          description: >-
            The robot's `--robot-id`.
        rate_hz:
          type: number
          exclusiveMinimum: 0
          maximum: 10000
          default: 100
          description: >-
            References per second.
        lambda1: {type: number, exclusiveMinimum: 0, maximum: 100, default: 0.5, description: 'Shen–Chesi (42), 1/s.'}
        lambda2: {type: number, exclusiveMinimum: 0, maximum: 100, default: 2.0, description: 'Shen–Chesi (43), 1/s.'}
        timeout_s: {type: number, exclusiveMinimum: 0, maximum: 86400, default: 120}
        metres_per_unit: {type: number, exclusiveMinimum: 0, maximum: 1000000, default: 1, description: 'The alpha of Shen–Chesi (44) for a plan that is not metric.'}
        allow_uncertified: {type: boolean, default: false}
    InlineExecutionRequest:
      description: >-
        Exactly one of `plan` (a plan as POST /v1/plans returned it, tracked
        as it is) and `request` (a plan request: the execution estimates,
        plans, certifies, probes and replans itself, docs/closed_loop.md).
      type: object
      additionalProperties: false
      required: [robot_id]
      oneOf:
        - required: [plan]
          not: {required: [replan]}
        - required: [request]
      properties:
        robot_id: {type: string, pattern: '^[A-Za-z0-9_.-]{1,128}$'}
        rate_hz: {type: number, exclusiveMinimum: 0, maximum: 10000, default: 100}
        lambda1: {type: number, exclusiveMinimum: 0, maximum: 100, default: 0.5}
        lambda2: {type: number, exclusiveMinimum: 0, maximum: 100, default: 2.0}
        timeout_s: {type: number, exclusiveMinimum: 0, maximum: 86400, default: 120}
        metres_per_unit: {type: number, exclusiveMinimum: 0, maximum: 1000000, default: 1}
        allow_uncertified: {type: boolean, default: false}
        plan: {type: object, description: 'A plan as `POST /v1/plans` returned it (schema Plan).'}
        request: {$ref: '#/components/schemas/PlanRequest'}
        replan:
          type: boolean
          default: true
          description: >-
            With `request`: replan from what the robot sees (tracking error,
            a feature lost, the estimate refined from the robot's views, or
            POST /v1/executions/{id}/replan).
    Execution:
      type: object
      additionalProperties: false
      required: [id, plan_id, robot_id, state, w, robot_w, feature_error_rms_px, feature_error_norm, visible_features,
                 feedback_age_s, elapsed_s, references_sent, reference_rate_hz, rate_hz, lambda1, lambda2, timeout_s, reason,
                 closed_loop, revision, phase, revisions, replans, estimates]
      properties:
        id: {type: string, pattern: '^[0-9a-f]{32}$'}
        plan_id: {type: string}
        robot_id: {type: string}
        state:
          description: |
            `pending` (sent, the robot has not taken it yet), `tracking`; the
            ends: `converged` (the robot reached the final reference),
            `aborted` (cancelled, or the server shut down), `watchdog` (the
            robot stopped: references late), `lost_features` (the robot
            stopped: too few features), `timeout` (`timeout_s` passed),
            `robot_lost` (the robot vanished, fell silent or restarted),
            `failed` (a closed loop could not go on with a certificate: a
            probe that separated nothing, a replan that could not certify
            when the current plan no longer held; `reason` says which).
          enum: [pending, tracking, converged, aborted, watchdog, lost_features, timeout, robot_lost, failed]
        w:
          type: number
          minimum: 0
          maximum: 1
          description: >-
            The path parameter of the last reference sent.
        robot_w:
          type: [number, 'null']
          description: >-
            The w the robot last tracked.
        feature_error_rms_px: {type: [number, 'null'], description: 'RMS of |pixel − planned pixel| over the tracked features, from the latest feedback.'}
        feature_error_norm: {type: [number, 'null'], description: '|s − s_p(w)| on the virtual plane.'}
        visible_features:
          type: [integer, 'null']
          description: >-
            Planned features the robot measured and used.
        feedback_age_s:
          type: [number, 'null']
          description: >-
            Seconds since the latest feedback (null before the first).
        elapsed_s:
          type: number
          minimum: 0
          description: >-
            Since the POST (until the end, once ended).
        references_sent: {type: integer, minimum: 0}
        reference_rate_hz:
          type: [number, 'null']
          description: >-
            Reference rate achieved.
        rate_hz: {type: number}
        lambda1: {type: number}
        lambda2: {type: number}
        timeout_s: {type: number}
        reason:
          type: [string, 'null']
          description: >-
            Why it ended, for a person.
        closed_loop:
          type: boolean
          description: >-
            Started with a request (POST /v1/executions `request`): the
            execution plans its own revisions.
        revision: {type: integer, minimum: 1, description: 'The plan revision the references are the clock for.'}
        phase:
          description: >-
            A closed loop's phase (null otherwise): `probing` (the robot
            follows a probe by kinematics), `tracking`, `replanning` (a
            replan is being planned; the robot goes on), `ended`.
          enum: [planning, probing, tracking, replanning, ended, null]
        revisions:
          type: array
          description: Every plan revision of a closed loop, the first one first.
          items: {$ref: '#/components/schemas/ExecutionRevision'}
        replans:
          type: array
          description: Every replan a closed loop asked for, and what came of it.
          items: {$ref: '#/components/schemas/ExecutionReplan'}
        estimates:
          type: array
          description: >-
            The estimate as it evolved: the two views' first, then each one
            the robot's views refined (the desired camera in the start frame).
            A refined one says `target_translates` (true when the views were
            explained by a target that moved: the kinematics' rotations
            only, the stated distance the scale; docs/closed_loop.md) and
            then `target_offset_m` (where the target had gone at the latest
            view, start frame, metres) with `target_offset_sigma_m`.
          items:
            type: object
            additionalProperties: false
            required: [time_s, source, estimate]
            properties:
              time_s: {type: number, minimum: 0}
              source: {enum: [two_views, probe, replan]}
              estimate: {type: object}
    ExecutionRevision:
      type: object
      additionalProperties: false
      required: [revision, kind, reason, plan_id, planned_at_s, switched_at_s, margins, probe, planning_ms, tracking]
      properties:
        revision: {type: integer, minimum: 1}
        kind: {enum: [plan, probe, replan]}
        reason: {type: string, description: 'Why it was planned.'}
        plan_id: {type: string, description: 'The plan, GET /v1/plans/{id}.'}
        planned_at_s: {type: number, minimum: 0, description: 'Since the execution began.'}
        switched_at_s: {type: [number, 'null'], description: 'When its references began (null: not yet).'}
        margins: {description: 'The certified margins of its plan (schema Margins).', type: [object, 'null']}
        probe:
          description: 'A probe''s separation and size (null otherwise): RevisionSummary `probe`.'
          type: [object, 'null']
        planning_ms: {type: number, minimum: 0}
        tracking:
          description: >-
            How the robot follows it: `image` (the planned image
            trajectories, Shen–Chesi (43)) or `kinematics` (the planned
            camera poses by the robot's own kinematics: a probe, or a plan
            while planned features are hidden, never final: the loop returns
            to the image once they are seen again).
          enum: [image, kinematics]
    ExecutionReplan:
      type: object
      additionalProperties: false
      required: [time_s, reason, outcome, detail, revision]
      properties:
        time_s: {type: number, minimum: 0}
        reason:
          description: >-
            `tracking_error` (a feature's tracking error used half the image
            room the plan certified), `feature_lost` (a planned feature not
            seen: the new plan is followed by the kinematics while it is
            hidden), `features_back` (every planned feature seen again: back
            to image tracking), `estimate_check` / `estimate_moved` (the
            estimate refined from the robot's views moved beyond its
            uncertainty, or sharpened to half of it), `requested` (POST
            /v1/executions/{id}/replan).
          enum: [tracking_error, feature_lost, features_back, estimate_check, estimate_moved, requested]
        outcome:
          description: >-
            `switched` (the robot took the new revision), `kept` (not
            certified, or too late for its switch instant, and the current
            plan still holds), `stopped` (not
            certified and the current plan no longer holds: the execution
            failed), `discarded` (the refined estimate did not move).
          enum: [switched, kept, stopped, discarded]
        detail: {type: string}
        revision: {type: [integer, 'null']}
    RevisionSummary:
      description: >-
        What a revision of a closed-loop execution is (api/revision_codec.h):
        a plan or a probe, the frame it was planned in (the camera it begins
        at, in the execution's start frame, metres), the estimate the robot's
        views resolved (`belief`), a probe's separation.
      type: object
      additionalProperties: false
      required: [kind, R_start_initial, t_start_initial_m]
      properties:
        kind: {enum: [plan, probe]}
        R_start_initial: {$ref: '#/components/schemas/Matrix3'}
        t_start_initial_m: {$ref: '#/components/schemas/Vector3'}
        belief: {type: object}
        probe:
          type: object
          additionalProperties: false
          required: [hypotheses, separation_px, separation_sigmas, translation, rotation_deg, R_start_probe, t_start_probe]
          properties:
            hypotheses: {type: integer, minimum: 2}
            separation_px: {type: number, minimum: 0, description: 'RMS over features of the hypotheses'' predicted pixels at the probe''s end, the closest pair.'}
            separation_sigmas: {type: number, minimum: 0}
            translation: {type: number, minimum: 0}
            rotation_deg: {type: number, minimum: 0}
            R_start_probe: {$ref: '#/components/schemas/Matrix3'}
            t_start_probe: {$ref: '#/components/schemas/Vector3'}
    RobotBusyProblem:
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code, field, execution_id]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 409}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code: {const: robot_busy}
        field: {const: /robot_id}
        execution_id:
          type: string
          description: >-
            The robot's active execution.
    NotReplannableProblem:
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 409}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code: {const: not_replannable}
    ExecutionNotFoundProblem:
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 404}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code: {const: execution_not_found}
    PlanNotExecutableProblem:
      description: '`plan_not_certified`: the plan is not certified (field `/allow_uncertified`); `plan_not_trackable`: a stored plan the robot cannot track.'
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code, field]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 422}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code: {enum: [plan_not_certified, plan_not_trackable]}
        field: {$ref: '#/components/schemas/JsonPointer'}
        errors:
          type: array
          items:
            type: object
            additionalProperties: false
            required: [code, field, message]
            properties:
              code: {type: string}
              field: {$ref: '#/components/schemas/JsonPointer'}
              message: {type: string}

    PlanNotFoundProblem:
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 404}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code: {const: plan_not_found}

    NotFoundProblem:
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 404}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code: {const: not_found}

    MethodNotAllowedProblem:
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 405}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code: {const: method_not_allowed}

    PayloadTooLargeProblem:
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 413}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code: {const: payload_too_large}

    UnsupportedMediaTypeProblem:
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 415}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code: {const: unsupported_media_type}

    ServerErrorProblem:
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 500}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code:
          description: '`solver_crashed`: the planning worker process died (e.g. a solver called exit() or abort()); `internal_error`: a bug.'
          enum: [solver_crashed, internal_error]

    ServiceUnavailableProblem:
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 503}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code:
          description: '`deadline_exceeded`: the request took longer than `--request-timeout-ms` (its worker was freed); `not_ready`: no planning worker is running (see `GET /readyz`); `overloaded`: every worker is busy and `--max-queued-plans` requests already wait; `dds_unavailable`: the execution routes have no DDS.'
          enum: [deadline_exceeded, not_ready, overloaded, dds_unavailable]

    UriTooLongProblem:
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 414}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code: {const: uri_too_long}

    UnauthorizedProblem:
      description: 'The route needs the bearer token (`Authorization: Bearer <token>`).'
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 401}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code: {const: unauthorized}

    RequestTimeoutProblem:
      description: 'The request head (`--header-timeout-ms`) or body (`--body-timeout-ms`) did not arrive in time.'
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 408}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code: {const: request_timeout}

    LengthRequiredProblem:
      description: 'A POST, PUT or PATCH without Content-Length or chunked transfer coding.'
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 411}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code: {const: length_required}

    RateLimitedProblem:
      description: 'The client''s address is over `--rate-limit-rps`.'
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 429}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code: {const: rate_limited}

    HeaderFieldsTooLargeProblem:
      description: 'The head is larger than `--max-header-bytes` or has more than `--max-header-fields` fields.'
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 431}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code: {const: header_fields_too_large}

    OverloadedProblem:
      description: 'No room for another connection (`--max-connections` are open and none is idle).'
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 503}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code: {const: overloaded}

    InsufficientStorageProblem:
      description: 'The plan needs more memory than a worker may use (`--worker-memory-bytes`).'
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 507}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code: {const: out_of_memory}

    BadRequestProblem:
      description: The request is not valid HTTP/1.1 (e.g. a malformed request line).
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code]
      properties:
        type: {$ref: '#/components/schemas/ProblemType'}
        title: {$ref: '#/components/schemas/ProblemTitle'}
        status: {const: 400}
        detail: {$ref: '#/components/schemas/ProblemDetail'}
        code: {const: bad_request}
