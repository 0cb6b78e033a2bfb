openapi: 3.1.0
jsonSchemaDialect: https://spec.openapis.org/oas/3.1/dialect/base
info:
  title: handeyed — hand-eye calibration daemon
  version: 0.1.0
  license:
    name: MIT
    identifier: MIT
  summary: Collect robot/camera pose pairs per session, solve AX = XB, keep the history.
  description: |
    `handeyed` collects pose pairs from a robot cell, one **session** per calibration, and solves
    the hand-eye problem `A X = X B` (by default with IDQ, the improved dual-quaternion method, with
    an exact L∞ translation step). Every request and response body is JSON unless stated otherwise;
    every error is an RFC 9457 problem document (`application/problem+json`, schema `Problem`).

    ## Frames

    - A pose `T_a_b` is the 4x4 rigid transform that maps coordinates in frame b to frame a
      (`p_a = T_a_b p_b`).
    - A **pair** is what the cell controller sends at one robot stop:
      `robot` = `T_base_flange` (flange or TCP in the robot base frame, from the robot controller) and
      `camera` = `T_cam_target` (calibration target in the camera frame; OpenCV's `target2cam`,
      ViSP's `cMo`).
    - **eye_in_hand** (camera on the flange): the result `X` is `T_flange_cam`, and the constant
      `Y` is `T_base_target`; `G_i X C_i = Y`.
    - **eye_to_hand** (camera fixed, target on the flange): `X` is `T_base_cam`, and `Y` is
      `T_flange_target`; `inv(G_i) X C_i = Y`.
    - Motions are built from two stops i < j: all pairs i < j (`pairing: all`, the default) or only
      consecutive stops (`pairing: consecutive`). Beyond 60 stops `all` forms an informative
      selection instead, at most 12 n motions from n stops (docs/conventions.md "Motions"), so that a
      solve's cost stays linear in the stops.

    ## Rotations and units

    - Quaternions are **Hamilton** quaternions, written **scalar first** (`{"w","x","y","z"}` or
      `quaternion_wxyz`); `quaternion_xyzw` is accepted for ROS/Eigen-style input. `q` and `-q` are the
      same rotation; outputs have `w >= 0`.
    - Euler sequences: upper case = intrinsic (rotating axes), lower case = extrinsic (fixed axes);
      `"ZYX"` means `R = Rz(a) Ry(b) Rx(c)`.
    - Lengths are metres (`m`) or millimetres (`mm`), angles radians (`rad`) or degrees (`deg`). A
      session's `units` (default `m` and `rad`) apply to the poses it receives; a pose's own
      `length_unit` / `angle_unit` override them; vendor formats fix their own units. Output lengths
      are in the session's length unit (every length-carrying object says which); output angles are
      in degrees where the field name ends in `_deg`, radians otherwise (`rotation_vector`).
    - Input validation: finite numbers only; a matrix's rotation block must have max |RᵀR − I| within
      the pose tolerance (the daemon's `pose_tolerance`, default 1e-3) and a positive determinant,
      and its last row `[0,0,0,1]` within it; a quaternion's norm must be within the tolerance of 1.
      Within it, controllers' rounded rotations are projected onto the nearest rotation (a matrix's
      polar factor, by SVD; a quaternion normalised), and the repair is reported: the session's and
      the calibration document's `diagnostics.repaired_poses` {count, max_deviation} and a line in
      `diagnostics.warnings`. Beyond it the pair is refused (422); arrays must have the right
      length. Every error
      names the JSON pointer (RFC 6901) of the offending field in `errors[].path`, e.g.
      `/pairs/3/robot/matrix/1/2`.

    ## Conventions

    - Session ids are server-generated, URL-safe strings (16 lower-case base32 characters).
    - Times are RFC 3339 strings in UTC.
    - Lists are paginated alike: `?limit=` (default 100, at most 1000) and `?cursor=` taken from the
      previous page's `next_cursor`, which is `null` on the last page. Cursors are opaque; a cursor
      keeps working while rows are added.
    - `GET /v1/sessions/{id}` carries an `ETag` (the session's `revision`, which grows on every change
      to the session, its pairs or its solves); `If-None-Match` with the current tag answers `304`
      with no body, so dashboards can poll cheaply. `GET /v1/sessions` does the same for a page of
      the list (its tag changes when a listed session changes, appears or goes).
    - Posting a pair whose `id` the session already holds acknowledges it as a duplicate and does not
      store it twice, so a controller may retry after a timeout without doubling a stop. `201` means
      the pairs are durable: they survive a crash of the daemon the instant after.
    - Auto-solve: once a session is ready (enough usable motions about at least two distinct axes),
      every accepted batch schedules a background solve; bursts are coalesced into one solve, and
      ingestion never waits for a solve.
    - Request bodies are limited to 8 MiB by default (`--body-limit`); larger bodies get `413`
      (at once when `Content-Length` declares more). A body whose length is ambiguous is refused
      before it is read and the connection closed: `Transfer-Encoding` together with
      `Content-Length`, or a `Content-Length` that is not one decimal number, gets `400`; a coding
      other than `chunked` gets `501`; more than 100 header fields get `431`; a body on a `GET`
      gets `400`. A request with neither header has no body. Over HTTP and HTTPS alike a request
      must arrive in bounded time, counted from its first byte: its headers (and, over HTTPS, the
      TLS handshake) within `--header-timeout` (10 s), all of it within `--request-timeout`
      (60 s); a slower client gets `408` (problem `request-timeout`) and the connection is closed.
      An idle connection (no byte of a next request) is closed after 5 s; one client address may
      hold at most `--max-connections-per-client` (4096) open connections, beyond which a new one
      is answered `503` (`too-many-connections`) and closed.
    - Every request but `/healthz` and `/readyz` must name the daemon in its `Host` header
      (`--allowed-hosts`), else `421`; a `POST`, `PATCH` or `DELETE` whose `Origin` header is not
      the daemon's own (`http://` or `https://` and the `Host`) gets `403` (`cross-origin`).
      Requests without `Origin` (curl, controllers, scripts) are not affected.
    - A key that appears twice in one JSON object gets `422` naming the second one's JSON pointer
      ("duplicate key"). Angles beyond ±1e4° (after unit conversion) get `422` at the component's
      path, as translations beyond 1e4 m do. The session `name` is at most 200 characters
      (Unicode code points, not bytes). The `Bearer` scheme is matched in any case.
    - Malformed JSON gets `400` whose `detail` says why and at which byte ("invalid JSON at byte 31:
      number out of range: '1e400'"); documents nested deeper than 64 levels are refused so.
      Translations beyond 10 km (1e4 m, after unit conversion) are rejected with `422` at the
      component's path. Client bytes a `detail` echoes that are not UTF-8 are written `\xFF`.
    - A method a path does not support gets `405` with an `Allow` header; every `GET` also answers
      `HEAD`. Every error, including `404` for an unknown path, is a problem document whose `type`
      is `https://handeye.dev/problems/<slug>`; match on the slug.

    ## Authentication

    When the daemon is configured with API tokens, every route except `/healthz`, `/readyz`, the
    dashboard page `/` and its files `/ui/{file}` (the page asks for a token itself) needs `Authorization: Bearer <token>`. Each token has one role, and each role includes the ones before it:
    `read` (every `GET`), `write` (create sessions, post poses, `PATCH` poses, solve) and `admin`
    (`DELETE`). A missing or unknown token gets `401` (with `WWW-Authenticate: Bearer`), a token whose
    role is too low `403`. With no tokens configured (loopback listeners only) authentication is off.
servers:
  - url: http://127.0.0.1:8080
    description: Default listener of handeyed
tags:
  - name: sessions
    description: Calibration sessions and their live status.
  - name: poses
    description: Pose pairs received for a session.
  - name: streams
    description: Unsynchronised robot and camera streams of a stream session, time-aligned by the solve.
  - name: solves
    description: Solving and the calibration history.
  - name: guidance
    description: Guided calibration, verifications and the drift state.
  - name: operations
    description: Health, readiness, metrics, this document and the dashboard.
security:
  - bearerAuth: [read]

paths:
  /v1/sessions:
    post:
      tags: [sessions]
      operationId: createSession
      summary: Create a session
      security:
        - bearerAuth: [write]
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/SessionCreate'
            example:
              name: cell 4 wrist camera
              configuration: eye_in_hand
              units: {length: mm, angle: deg}
              solver: {method: idq, translation_norm: linf, refine: true}
              auto_solve: {enabled: true, min_rotation_deg: 5, min_axis_angle_deg: 10}
      responses:
        '201':
          description: Created. The body is the new session's status document.
          headers:
            Location:
              $ref: '#/components/headers/Location'
            ETag:
              $ref: '#/components/headers/ETag'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Session'
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '421':
          $ref: '#/components/responses/MisdirectedRequest'
        '422':
          $ref: '#/components/responses/UnprocessableEntity'
        '503':
          $ref: '#/components/responses/ServiceUnavailable'
        '507':
          $ref: '#/components/responses/InsufficientStorage'
    get:
      tags: [sessions]
      operationId: listSessions
      summary: List sessions
      description: Sessions with their live status, oldest first, one page at a time.
      parameters:
        - $ref: '#/components/parameters/Limit'
        - $ref: '#/components/parameters/Cursor'
      responses:
        '200':
          description: One page of sessions.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/SessionList'
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '421':
          $ref: '#/components/responses/MisdirectedRequest'
        '503':
          $ref: '#/components/responses/ServiceUnavailable'

  /v1/sessions/{id}:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    get:
      tags: [sessions]
      operationId: getSession
      summary: A session and its live status
      parameters:
        - $ref: '#/components/parameters/IfNoneMatch'
      responses:
        '200':
          description: The session's status document.
          headers:
            ETag:
              $ref: '#/components/headers/ETag'
            Cache-Control:
              $ref: '#/components/headers/CacheControl'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Session'
        '304':
          $ref: '#/components/responses/NotModified'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '404':
          $ref: '#/components/responses/NotFound'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '421':
          $ref: '#/components/responses/MisdirectedRequest'
        '503':
          $ref: '#/components/responses/ServiceUnavailable'
    delete:
      tags: [sessions]
      operationId: deleteSession
      summary: Delete a session with its pairs and solves
      security:
        - bearerAuth: [admin]
      responses:
        '204':
          description: Deleted. No body.
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '404':
          $ref: '#/components/responses/NotFound'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '421':
          $ref: '#/components/responses/MisdirectedRequest'
        '503':
          $ref: '#/components/responses/ServiceUnavailable'

  /v1/sessions/{id}/poses:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    post:
      tags: [poses]
      operationId: addPoses
      summary: Add pose pairs
      description: |
        Three request forms:

        - `application/json`, **one pair** object: stored, or rejected with `422`.
        - `application/json`, **`{"pairs": [...]}`**: atomic, all pairs stored or none; one invalid
          pair rejects the whole batch with `422` (every error names its JSON path, e.g.
          `/pairs/3/robot/matrix/1/2`; the first 100 are listed) and nothing is stored.
        - `application/x-ndjson`, **one pair per line**, which may be streamed with chunked transfer
          encoding: each valid line is stored (one transaction per received chunk, durable before the
          next is read), an invalid line is reported and skipped. The response lists one result per
          non-blank line (`{"line", "index"}`, with `"duplicate": true` for a duplicate, or
          `{"line", "errors"}`; only the first 100 rejected lines are listed, `rejected_unlisted`
          counts the others); lines are numbered from 1 counting blank ones, which are skipped;
          error paths are relative to the line's pair (`/robot/quaternion`). The status is `201` when
          at least one line was stored or acknowledged, `422` (with the same body) when every line
          was rejected. A storage error, a conflict or a full session mid-stream answers with its
          problem (with `accepted`, `duplicates` and the `lines` so far); lines of earlier chunks
          stay stored, none of the chunk that failed, and the rest of the stream is not read.

        A pair whose `id` the session already holds (or which repeats an `id` earlier in the same
        request) with the same content (both canonical matrices equal within 1e-12, and the stored
        pair not excluded) is acknowledged as a duplicate with the index it already has, and is not
        stored again. The same `id` with different content (a controller whose stop counter
        restarted) is `409` `conflict`: nothing of the batch is stored, and the problem names the
        pair (`batch_index`, `id`, `line` for NDJSON) and what it collides with (`stored_index`, or
        `earlier_batch_index`). A batch that would take the session past `max_pairs_per_session`
        pairs (20,000 by default; duplicates do not count) is `409` `session-full` and stores
        nothing. `201` means the stored pairs are durable. Once the session is ready and auto-solve is
        enabled, an accepted batch schedules a background solve; the response never waits for it.
      security:
        - bearerAuth: [write]
      requestBody:
        required: true
        content:
          application/json:
            schema:
              oneOf:
                - $ref: '#/components/schemas/Pair'
                - $ref: '#/components/schemas/PairBatch'
            examples:
              one:
                summary: One pair
                value:
                  id: stop-001
                  robot: {format: ur, values: [0.412, -0.133, 0.305, 2.221, -2.221, 0.0]}
                  camera: {translation: [0.02, -0.01, 0.48], quaternion: {w: 0.98, x: 0.0, y: 0.199, z: 0.0}}
              batch:
                summary: An atomic batch
                value:
                  pairs:
                    - id: stop-001
                      robot: {translation: [412, -133, 305], euler: {sequence: ZYX, angles: [10, 0, 180]}, length_unit: mm, angle_unit: deg}
                      camera: {translation: [0.02, -0.01, 0.48], quaternion_wxyz: [0.98, 0.0, 0.199, 0.0]}
                    - id: stop-002
                      robot: {matrix: [[1, 0, 0, 0.4], [0, -1, 0, -0.1], [0, 0, -1, 0.3], [0, 0, 0, 1]]}
                      camera: {translation: [0.0, 0.01, 0.5], rotation_vector: [0.1, 0.2, 0.0]}
          application/x-ndjson:
            schema:
              type: string
              description: >-
                Newline-delimited JSON: one `Pair` object per line (each line must be a complete JSON
                object; see the `Pair` schema).
            example: |
              {"id":"stop-001","robot":{"format":"kuka","values":[412,-133,305,10,0,180]},"camera":{"translation":[0.02,-0.01,0.48],"quaternion_xyzw":[0,0.199,0,0.98]}}
              {"id":"stop-002","robot":{"format":"kuka","values":[430,-120,310,40,5,175]},"camera":{"translation":[0.01,-0.02,0.47],"quaternion_xyzw":[0.05,0.2,0,0.978]}}
      responses:
        '201':
          description: >-
            Stored (all pairs of a JSON request; for NDJSON, every valid line). The body depends on
            the request form: `IngestResult` for JSON requests, `NdjsonIngestResult` for NDJSON ones.
          content:
            application/json:
              schema:
                oneOf:
                  - $ref: '#/components/schemas/IngestResult'
                  - $ref: '#/components/schemas/NdjsonIngestResult'
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '404':
          $ref: '#/components/responses/NotFound'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '409':
          $ref: '#/components/responses/PairConflictOrSessionFull'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '421':
          $ref: '#/components/responses/MisdirectedRequest'
        '422':
          description: >-
            JSON request: a pair is invalid and nothing was stored (a problem whose `errors` name
            every offending field). NDJSON request: every line was rejected (the line-by-line
            result).
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
            application/json:
              schema:
                $ref: '#/components/schemas/NdjsonIngestResult'
        '503':
          $ref: '#/components/responses/ServiceUnavailable'
        '507':
          $ref: '#/components/responses/InsufficientStorage'
    get:
      tags: [poses]
      operationId: listPoses
      summary: The pairs as received, in arrival order
      parameters:
        - $ref: '#/components/parameters/Limit'
        - $ref: '#/components/parameters/Cursor'
      responses:
        '200':
          description: One page of pairs.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/PairList'
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '404':
          $ref: '#/components/responses/NotFound'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '421':
          $ref: '#/components/responses/MisdirectedRequest'
        '503':
          $ref: '#/components/responses/ServiceUnavailable'

  /v1/sessions/{id}/poses/{index}:
    parameters:
      - $ref: '#/components/parameters/SessionId'
      - $ref: '#/components/parameters/PoseIndex'
    patch:
      tags: [poses]
      operationId: updatePose
      summary: Exclude a pair from solves, or include it again
      description: >-
        Leave a bad stop out of solves (`{"excluded": true}`) or bring it back. The pair itself is
        never changed or deleted; indices stay as they are. May schedule an auto-solve.
      security:
        - bearerAuth: [write]
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/PairPatch'
            example: {excluded: true}
      responses:
        '200':
          description: The pair after the change.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/StoredPair'
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '404':
          $ref: '#/components/responses/NotFound'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '421':
          $ref: '#/components/responses/MisdirectedRequest'
        '422':
          $ref: '#/components/responses/UnprocessableEntity'
        '503':
          $ref: '#/components/responses/ServiceUnavailable'
        '507':
          $ref: '#/components/responses/InsufficientStorage'

  /v1/sessions/{id}/streams/{stream}:
    parameters:
      - $ref: '#/components/parameters/SessionId'
      - $ref: '#/components/parameters/Stream'
    post:
      tags: [streams]
      operationId: addStreamSamples
      summary: Add timed samples to a stream session's robot or camera stream
      description: |
        For sessions created with `"pairing": "stream"` (issue 16): the robot's poses
        (`T_base_flange`, e.g. 100-500 Hz) and the camera's (`T_cam_target`, e.g. 10-30 Hz) arrive as
        two streams, each sample with its time `t` in seconds on its sender's clock. The clocks need
        not agree: the solve estimates their offset δ (robot time = camera time + δ) unless the
        session fixes it (`time_offset_s`).

        The same three request forms as `.../poses`: one `StreamSample`, an atomic
        `{"samples": [...]}` (one invalid sample rejects the batch with `422`, errors naming e.g.
        `/samples/3/t`), or `application/x-ndjson` with one sample per line (stored chunk by chunk,
        answered line by line). A stream holds one sample per time: a sample resent with the same
        `t` and pose is acknowledged as a duplicate with its index; another pose at a stored time is
        `409` `conflict` naming `batch_index` and `t`, and nothing of the batch is stored. A stream
        past `max_stream_samples` (200,000 by default) is `409` `session-full`. `201` means the
        samples are durable; an accepted batch schedules a background solve once both streams hold
        10 samples over overlapping times. A session that takes pairs answers `409`.
      security:
        - bearerAuth: [write]
      requestBody:
        required: true
        content:
          application/json:
            schema:
              oneOf:
                - $ref: '#/components/schemas/StreamSample'
                - $ref: '#/components/schemas/StreamSampleBatch'
            examples:
              batch:
                summary: Two robot samples
                value:
                  samples:
                    - t: 1487321563.68
                      pose: {translation: [0.6177, 0.0326, 0.8919], quaternion: {w: -0.4506, x: 0.5348, y: -0.5142, z: -0.4965}}
                    - t: 1487321563.70
                      pose: {translation: [0.6178, 0.0323, 0.8914], quaternion: {w: -0.4507, x: 0.5343, y: -0.5148, z: -0.4962}}
          application/x-ndjson:
            schema:
              type: string
              description: One `StreamSample` object per line.
            example: |
              {"t":1487321563.1803,"pose":{"translation":[0.4253,0.1668,0.7991],"quaternion":{"w":0.1270,"x":0.7209,"y":-0.6477,"z":-0.2116}}}
      responses:
        '201':
          description: Stored (`IngestResult` for JSON requests, `NdjsonIngestResult` for NDJSON).
          content:
            application/json:
              schema:
                oneOf:
                  - $ref: '#/components/schemas/IngestResult'
                  - $ref: '#/components/schemas/NdjsonIngestResult'
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          $ref: '#/components/responses/PairConflictOrSessionFull'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '422':
          $ref: '#/components/responses/UnprocessableEntity'
        '503':
          $ref: '#/components/responses/ServiceUnavailable'
        '507':
          $ref: '#/components/responses/InsufficientStorage'
    get:
      tags: [streams]
      operationId: listStreamSamples
      summary: One stream's samples as received, in arrival order
      parameters:
        - $ref: '#/components/parameters/Limit'
        - $ref: '#/components/parameters/Cursor'
      responses:
        '200':
          description: One page of samples.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/StreamSampleList'
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/NotFound'
        '503':
          $ref: '#/components/responses/ServiceUnavailable'

  /v1/sessions/{id}/streams:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    get:
      tags: [streams]
      operationId: getStreams
      summary: Both streams at a glance, aligned by the latest solve's offset
      description: >-
        Each stream's sample count, time span and rate, the latest solve's `time_offset` (null
        before one), and both angular-speed curves (rad/s; at most 600 points each) on the robot
        clock, times relative to `t0`: the camera's shifted by δ, so that aligned streams overlay.
        The dashboard draws these. `409` for a session that takes pairs.
      responses:
        '200':
          description: The streams' summary.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/StreamView'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          description: The session takes pairs, not streams.
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '503':
          $ref: '#/components/responses/ServiceUnavailable'

  /v1/sessions/{id}/solve:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    post:
      tags: [solves]
      operationId: solveSession
      summary: Solve now (synchronously)
      parameters:
        - $ref: '#/components/parameters/IncludeMotions'
      description: >-
        Solves the session's non-excluded pairs with the session's solver settings, overridden by any
        field of the body (an empty body or `{}` uses the session's settings), stores the result in
        the history (trigger `manual`) and returns the calibration document. Degenerate data (too few
        usable motions, rotations about one axis) answer `409` with the reason; so do inconsistent
        data (`type` ending in `inconsistent`: robot and camera translations in different length
        units, judged by the motions' screw pitches); the attempt is recorded in the session's
        `state` and `state_reason`. The solve records the session
        revision it read the pairs at: when the pairs changed while it ran (a pair excluded, new
        stops), the document is answered and kept in the history with `"stale": true`, never
        becomes the latest calibration, and the session is solved again on its current pairs. A
        solve that cannot be stored (`507`) leaves the session `failed` with the reason. A stream
        session is solved from its streams (time-aligned). The solve takes the session's solve
        claim, as background solves do: while another solve of the session runs (on this daemon or
        another one on the same PostgreSQL database) it waits, up to 20 s, then answers `409`
        `solving`.
      security:
        - bearerAuth: [write]
      requestBody:
        required: false
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/SolveRequest'
            example: {method: idq, translation_norm: linf, refine: true}
      responses:
        '200':
          description: The calibration document of this solve.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Calibration'
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '404':
          $ref: '#/components/responses/NotFound'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '409':
          $ref: '#/components/responses/NotReady'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '421':
          $ref: '#/components/responses/MisdirectedRequest'
        '422':
          $ref: '#/components/responses/UnprocessableEntity'
        '500':
          $ref: '#/components/responses/SolveFailed'
        '503':
          $ref: '#/components/responses/ServiceUnavailable'
        '507':
          $ref: '#/components/responses/InsufficientStorage'

  /v1/sessions/{id}/calibration:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    get:
      tags: [solves]
      operationId: getCalibration
      summary: The latest calibration document, or an export of it
      parameters:
        - $ref: '#/components/parameters/IncludeMotions'
        - name: format
          in: query
          required: false
          description: >-
            `json` (default): the calibration document. `opencv`: OpenCV FileStorage YAML
            (`%YAML:1.0`) with `X`, `Y` (4x4 `!!opencv-matrix`, dt `d`), `R_X`, `t_X` (the
            document's length unit), `configuration`, `length_unit`, `parent_frame`, `child_frame`,
            `rotation_rms_deg`, `translation_rms`. `ros`: YAML with `parent_frame`, `child_frame`,
            `translation {x, y, z}` (metres), `rotation {x, y, z, w}` and the equivalent
            `ros2 run tf2_ros static_transform_publisher` line as a comment. `urdf`: a robot with
            the fixed joint from X's parent frame to the camera, `origin xyz` in metres and `rpy`
            (fixed-axis roll, pitch, yaw) in radians. `summary`: a few lines for a person. Numbers
            in the machine formats have 17 significant digits; frame names are the session's
            `frames`. Any other value answers `400`.
          schema:
            type: string
            enum: [json, opencv, ros, urdf, summary]
            default: json
      responses:
        '200':
          description: The calibration document of the session's latest solve, or its export.
          headers:
            ETag:
              $ref: '#/components/headers/CalibrationETag'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Calibration'
            application/yaml:
              schema:
                type: string
              example: "parent_frame: tool0\nchild_frame: camera_optical_frame\n..."
            application/xml:
              schema:
                type: string
            text/plain:
              schema:
                type: string
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '404':
          $ref: '#/components/responses/NotFound'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '409':
          description: >-
            `not-ready` (see NotReady) while the session has no calibration, or
            `motions-unavailable` with `?include=motions` when the solve's pairs can no longer be
            reconstructed.
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '421':
          $ref: '#/components/responses/MisdirectedRequest'
        '503':
          $ref: '#/components/responses/ServiceUnavailable'

  /v1/sessions/{id}/solves:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    get:
      tags: [solves]
      operationId: listSolves
      summary: The solve history, newest first
      parameters:
        - $ref: '#/components/parameters/Limit'
        - $ref: '#/components/parameters/Cursor'
      responses:
        '200':
          description: One page of solve summaries, newest first.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/SolveList'
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '404':
          $ref: '#/components/responses/NotFound'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '421':
          $ref: '#/components/responses/MisdirectedRequest'
        '503':
          $ref: '#/components/responses/ServiceUnavailable'

  /v1/sessions/{id}/solves/{n}:
    parameters:
      - $ref: '#/components/parameters/SessionId'
      - $ref: '#/components/parameters/SolveNumber'
    get:
      tags: [solves]
      operationId: getSolve
      summary: One solve of the history
      parameters:
        - $ref: '#/components/parameters/IncludeMotions'
      responses:
        '200':
          description: >-
            The solve with its options and full calibration document (its summary alone when
            pruned).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Solve'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '404':
          $ref: '#/components/responses/NotFound'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '409':
          $ref: '#/components/responses/MotionsUnavailable'
        '421':
          $ref: '#/components/responses/MisdirectedRequest'
        '503':
          $ref: '#/components/responses/ServiceUnavailable'

  /v1/sessions/{id}/verifications:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    post:
      tags: [guidance]
      operationId: postVerification
      summary: Test one pose pair against the latest solve (does X still hold?)
      description: >-
        The measured camera pose against the one the latest solve's X and Y predict for the robot
        pose (eye-in-hand `inv(X) inv(G) Y`, eye-to-hand `inv(X) G Y`), with the solve's
        covariance of X and Y propagated and the camera and robot noise; a χ² test with 6 degrees
        of freedom at the session's `verification_alpha`. Stored; never part of a solve. Updates
        the session's `drift`.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/Pair'}
      responses:
        '201':
          description: The verdict, stored.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Verification'}
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          $ref: '#/components/responses/NotReady'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '421':
          $ref: '#/components/responses/MisdirectedRequest'
        '422':
          $ref: '#/components/responses/UnprocessableEntity'
        '507':
          $ref: '#/components/responses/InsufficientStorage'
    get:
      tags: [guidance]
      operationId: listVerifications
      summary: The verifications, oldest first
      parameters:
        - $ref: '#/components/parameters/Limit'
        - $ref: '#/components/parameters/Cursor'
      responses:
        '200':
          description: One page of verifications.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/VerificationList'}
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '404':
          $ref: '#/components/responses/NotFound'
        '421':
          $ref: '#/components/responses/MisdirectedRequest'

  /v1/sessions/{id}/suggestions:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    get:
      tags: [guidance]
      operationId: getSuggestions
      summary: Where to stop next, best first
      description: >-
        After a solve, candidate stops that keep the target in view (the session's `view` and
        `workspace`) ranked by the 1σ uncertainty of X predicted after adding each (one Gauss–Newton
        information update per candidate at the current estimate, with the noise model); the
        objective is max(σ_rot / target_rot, σ_trans / target_trans), or the sum in degrees and
        millimetres without a target. Before the first solve, a default plan around the first
        stop (`plan: default`).
      parameters:
        - name: count
          in: query
          schema: {type: integer, minimum: 1, maximum: 10, default: 3}
      responses:
        '200':
          description: The suggestions.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Suggestions'}
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          $ref: '#/components/responses/NotReady'
    post:
      tags: [guidance]
      operationId: rankSuggestions
      summary: Rank the controller's own candidate robot poses
      description: >-
        As GET, on the given robot poses (`T_base_flange`, any pose form, the session's units);
        candidates whose predicted camera pose leaves the view are left out and counted in
        `out_of_view`. Needs a solve (409 before).
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [candidates]
              additionalProperties: false
              properties:
                candidates:
                  type: array
                  minItems: 1
                  maxItems: 10000
                  items: {$ref: '#/components/schemas/Pose'}
                count: {type: integer, minimum: 1, maximum: 10, default: 3}
      responses:
        '200':
          description: The ranked candidates.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Suggestions'}
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          $ref: '#/components/responses/NotReady'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '422':
          $ref: '#/components/responses/UnprocessableEntity'

  /healthz:
    get:
      tags: [operations]
      operationId: health
      summary: Liveness
      description: The process is up and serving HTTP. Needs no token.
      security: []
      responses:
        '200':
          description: Alive.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Health'
              example: {status: ok}
        '405':
          $ref: '#/components/responses/MethodNotAllowed'

  /readyz:
    get:
      tags: [operations]
      operationId: ready
      summary: Readiness
      description: >-
        `200` when the database answers, `503` otherwise (also while the daemon shuts down, and
        once the background integrity check of a SQLite database (`--integrity-check
        background`, the default) has found damage: the problem's detail names it). Needs no
        token.
      security: []
      responses:
        '200':
          description: Ready to serve.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Health'
              example: {status: ready}
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '503':
          $ref: '#/components/responses/ServiceUnavailable'

  /metrics:
    get:
      tags: [operations]
      operationId: metrics
      summary: Prometheus metrics
      description: >-
        Prometheus text exposition format (version 0.0.4). Families include
        `handeye_http_requests_total` (by method, route pattern and status; a method other than
        HTTP's own is counted as `other`), `handeye_http_request_duration_seconds` (by route),
        `handeye_poses_stored_total`, `handeye_sessions` (by state: every state, 0 where no
        session is in it), `handeye_session_drifted` (1 for each session whose drift state is
        `drifted`), `handeye_solves_total` (by trigger and outcome) and
        `handeye_solve_duration_seconds`.
      responses:
        '200':
          description: The metrics.
          content:
            text/plain; version=0.0.4:
              schema:
                type: string
              example: |
                # HELP handeye_solves_total Solves run, by trigger and outcome.
                # TYPE handeye_solves_total counter
                handeye_solves_total{trigger="auto",outcome="solved"} 3
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '421':
          $ref: '#/components/responses/MisdirectedRequest'

  /v1/openapi.yaml:
    get:
      tags: [operations]
      operationId: openapi
      summary: This document
      description: The OpenAPI 3.1 description of this API, as built into the daemon.
      responses:
        '200':
          description: The OpenAPI document (YAML).
          content:
            application/yaml:
              schema:
                type: string
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '421':
          $ref: '#/components/responses/MisdirectedRequest'

  /:
    get:
      tags: [operations]
      operationId: dashboard
      summary: The dashboard page
      description: >-
        A self-contained HTML page that lists the sessions and shows a session's status, pairs,
        residuals and history live (it polls `GET /v1/sessions/{id}` with `If-None-Match`). The page
        itself needs no token; it asks for one when the API does.
      security: []
      responses:
        '200':
          description: The dashboard.
          content:
            text/html:
              schema:
                type: string
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '421':
          $ref: '#/components/responses/MisdirectedRequest'

  /ui/{file}:
    get:
      tags: [operations]
      operationId: dashboardFile
      summary: A file of the dashboard page
      description: >-
        The dashboard's scripts and style sheet (`app.js`, `api.js`, `views.js`, `charts.js`,
        `geometry.js`, `style.css`, `index.html`), built into the daemon. Served with an `ETag` and
        `Cache-Control: no-cache` (`If-None-Match` answers `304`). Needs no token.
      security: []
      parameters:
        - name: file
          in: path
          required: true
          description: The file name, e.g. `app.js`.
          schema:
            type: string
            pattern: '^[A-Za-z0-9_-]{1,64}\.[a-z]{1,8}$'
      responses:
        '200':
          description: The file, as `text/javascript`, `text/css` or `text/html`.
          headers:
            ETag:
              description: A strong tag of the file's bytes.
              schema:
                type: string
            Cache-Control:
              $ref: '#/components/headers/CacheControl'
          content:
            text/javascript:
              schema:
                type: string
            text/css:
              schema:
                type: string
        '304':
          description: The tag in `If-None-Match` is current. No body.
        '404':
          $ref: '#/components/responses/NotFound'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '421':
          $ref: '#/components/responses/MisdirectedRequest'

components:
  securitySchemes:
    bearerAuth:
      type: http
      scheme: bearer
      description: >-
        An API token from the daemon's configuration, sent as `Authorization: Bearer <token>`.
        The security requirements list the least role an operation needs: `read` < `write` < `admin`
        (each role includes the ones before it).

  parameters:
    SessionId:
      name: id
      in: path
      required: true
      description: The session id (server-generated, URL-safe).
      schema:
        type: string
        pattern: '^[A-Za-z0-9_-]{1,64}$'
        examples: [k3v7q2m9x4p8t6wa]
    PoseIndex:
      name: index
      in: path
      required: true
      description: The pair's index (0-based arrival order within the session).
      schema:
        type: integer
        minimum: 0
    Stream:
      name: stream
      in: path
      required: true
      description: '`robot` (`T_base_flange` samples) or `camera` (`T_cam_target` samples).'
      schema:
        type: string
        enum: [robot, camera]
    SolveNumber:
      name: n
      in: path
      required: true
      description: The solve's number (1-based within the session, in the order solves were stored).
      schema:
        type: integer
        minimum: 1
    Limit:
      name: limit
      in: query
      required: false
      description: Page size. Values outside 1..1000 are rejected with `400`.
      schema:
        type: integer
        minimum: 1
        maximum: 1000
        default: 100
    IncludeMotions:
      name: include
      in: query
      required: false
      description: >-
        `motions` adds the per-motion residuals (`residuals.per_motion`, one row per motion used:
        thousands of rows for a long run), left out by default; the per-stop residuals are always
        there. The daemon stores a pose session's solve without these rows and forms them again
        on request from the solve's X and the pairs its per-pose rows list (later exclusions,
        inclusions and pairs do not change them): the same rows the solve computed, to rounding.
        When that solve's pairs can no longer be reconstructed the answer is `409`
        `motions-unavailable` with the reason, never rows of other data. Any other value answers
        `400`.
      schema:
        type: string
        enum: [motions]
    Cursor:
      name: cursor
      in: query
      required: false
      description: >-
        Opaque cursor, the `next_cursor` of the previous page. Omit it for the first page. A cursor
        that cannot be decoded is rejected with `400`.
      schema:
        type: string
    IfNoneMatch:
      name: If-None-Match
      in: header
      required: false
      description: An ETag from an earlier response; if it is still current the answer is `304`.
      schema:
        type: string
        examples: ['"17"']

  headers:
    ETag:
      description: The session's current revision as an entity tag.
      schema:
        type: string
        examples: ['"17"']
    CalibrationETag:
      description: >-
        An entity tag of this calibration: the session revision at which it was read. It changes
        whenever the latest calibration does, but not with every change to the session (new pairs
        leave it until they are solved). The daemon keeps rendered calibrations and answers them
        without reading the database until a new solve is stored.
      schema:
        type: string
        examples: ['"17"']
    Location:
      description: The new session's URL, `/v1/sessions/{id}`.
      schema:
        type: string
        format: uri-reference
    Allow:
      description: The methods the path supports.
      schema:
        type: string
        examples: [GET, DELETE]
    WWWAuthenticate:
      description: '`Bearer` (with an `error` parameter when a token was given but is invalid).'
      schema:
        type: string
    CacheControl:
      description: '`no-cache`: revalidate with `If-None-Match` before using a stored copy.'
      schema:
        type: string

  responses:
    NotModified:
      description: The tag in `If-None-Match` is current. No body.
      headers:
        ETag:
          $ref: '#/components/headers/ETag'
        Cache-Control:
          $ref: '#/components/headers/CacheControl'
    BadRequest:
      description: >-
        The request is malformed (`bad-json`: the body is not JSON, or nests deeper than 64
        levels, `detail` says why and at which byte; `bad-request`: a query parameter is out of
        range, a cursor is not one the daemon issued, the body ended early, or its framing is
        ambiguous).
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    Unauthorized:
      description: A bearer token is required and was missing or invalid.
      headers:
        WWW-Authenticate:
          $ref: '#/components/headers/WWWAuthenticate'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    Forbidden:
      description: >-
        The token's role is too low for this operation (`forbidden`), or a state-changing request
        (`POST`, `PATCH`, `DELETE`) carries an `Origin` that is not the daemon's own
        (`cross-origin`: a page of another site).
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    MisdirectedRequest:
      description: >-
        The `Host` header names a host this daemon does not serve (`misdirected-request`): not
        one of `--allowed-hosts` (default: `localhost`, `127.0.0.1`, `::1`, the listen address and
        the machine's host name). A page that rebinds its own name to the daemon's address (DNS
        rebinding) gets this. `/healthz` and `/readyz` answer whatever the `Host`.
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    NotFound:
      description: No such session (or pair, or solve, or path) (`not-found`).
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    MethodNotAllowed:
      description: The path exists but does not support the request's method.
      headers:
        Allow:
          $ref: '#/components/headers/Allow'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    NotReady:
      description: >-
        The session cannot be (or has not been) solved yet: fewer than two usable motions, rotations
        about a single axis, or no solve stored so far. The problem's `type` ends in `not-ready` and
        its `detail` is the readiness reason, phrased so a person can act on it.
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
          example:
            type: https://handeye.dev/problems/not-ready
            title: No calibration yet
            status: 409
            detail: 'all rotations are about one axis: rotate the tool about a second axis'
    MotionsUnavailable:
      description: >-
        `?include=motions` of a solve whose pairs can no longer be reconstructed (a pair its
        document lists is not stored, or the motions formed again do not reproduce its residual
        summary): the problem's `type` ends in `motions-unavailable` and its `detail` says why.
        The document without `?include=motions` is still served.
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
          example:
            type: https://handeye.dev/problems/motions-unavailable
            title: Per-motion residuals unavailable
            status: 409
            detail: >-
              the per-motion residuals of this solve cannot be formed again: pair 7 of the solve
              is not stored any more
    PayloadTooLarge:
      description: The request body is over the limit (8 MiB by default).
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    UnsupportedMediaType:
      description: >-
        The `Content-Type` is not one this operation accepts (`application/json`, and for posting
        poses also `application/x-ndjson`).
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    UnprocessableEntity:
      description: >-
        The body is JSON but invalid: each entry of `errors` names the JSON pointer of an offending
        field and the reason. For a pose batch nothing is stored.
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
          example:
            type: https://handeye.dev/problems/invalid-input
            title: Invalid input
            status: 422
            detail: '/pairs/3/robot/matrix: matrix is not a rigid transform: |RᵀR - I| = 0.012 exceeds 1e-06'
            errors:
              - path: /pairs/3/robot/matrix
                message: 'matrix is not a rigid transform: |RᵀR - I| = 0.012 exceeds 1e-06'
    SolveFailed:
      description: The solver failed for a reason other than degenerate data (`solve-failed`).
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    PairConflictOrSessionFull:
      description: >-
        Nothing of the request was stored. `conflict`: a pair's `id` is already taken by a pair of
        different content (stored, or earlier in the same batch); `batch_index` and `id` name the
        pair, `errors[0].path` its `id` field, `stored_index` or `earlier_batch_index` the other
        one. `session-full`: the session would hold more than `max_pairs_per_session` pairs.
        NDJSON: the problem also holds `accepted`, `duplicates` and `lines` for earlier chunks.
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
          examples:
            conflict:
              value:
                type: https://handeye.dev/problems/conflict
                title: Conflict
                status: 409
                detail: >-
                  pair 2 of the batch: id 'stop-1' is taken: stored pair 1 has this id with a
                  different pose (robot matrices differ by up to 0.278, camera matrices by up to
                  0.289); send a new id for a new stop. Nothing of the batch was stored.
                errors:
                  - path: /pairs/2/id
                    message: "id 'stop-1' is taken: stored pair 1 has this id with a different pose (...)"
                batch_index: 2
                id: stop-1
                stored_index: 1
            session-full:
              value:
                type: https://handeye.dev/problems/session-full
                title: Session full
                status: 409
                detail: >-
                  session 'jtwhkb7tasnji2rk' holds 20000 pairs: 3 more would pass the limit of
                  20000 (max_pairs_per_session); nothing of this request was stored
    InsufficientStorage:
      description: The database's disk is full; nothing was stored. Retry once space is freed.
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    ServiceUnavailable:
      description: >-
        The database does not answer or is read-only (`storage-unavailable`, `read-only`; for
        `/readyz`, `not-ready`). Nothing was stored; retry later. Any request may also get `503`
        `too-many-connections` (and the connection closed) when its client address already holds
        `--max-connections-per-client` (4096) open connections.
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'

  schemas:
    # ---------------------------------------------------------------- errors
    Problem:
      type: object
      description: RFC 9457 problem details, served as `application/problem+json`.
      required: [type, title, status]
      properties:
        type:
          type: string
          format: uri-reference
          description: >-
            `https://handeye.dev/problems/<slug>`; clients should match on the slug: `bad-json`,
            `bad-request`, `unauthorized`, `forbidden`, `not-found`, `method-not-allowed`,
            `not-ready`, `payload-too-large`, `unsupported-media-type`, `invalid-input`,
            `storage-full`, `storage-unavailable`, `read-only`, `solve-failed`, `conflict`,
            `session-full`, `header-fields-too-large`, `uri-too-long`, `not-implemented`,
            `request-timeout`, `misdirected-request`, `cross-origin`, `too-many-connections`,
            `duplicate`, `solving`, `inconsistent`, `motions-unavailable`; and for faults of the daemon (`500`):
            `storage-error` (a corrupt database), `export-failed`, `internal-error`, and
            `http-error` for a status the daemon answered without a handler.
          examples: [https://handeye.dev/problems/not-ready]
        title:
          type: string
          description: A short, fixed summary of the kind of problem.
        status:
          type: integer
          description: The HTTP status code.
        detail:
          type: string
          description: What went wrong in this occurrence, for a person.
        instance:
          type: string
          format: uri-reference
        errors:
          type: array
          description: For validation problems, one entry per offending field.
          items:
            $ref: '#/components/schemas/FieldError'
    FieldError:
      type: object
      required: [path, message]
      properties:
        path:
          type: string
          description: JSON pointer (RFC 6901) of the offending field; `""` is the document itself.
          examples: [/pairs/3/robot/matrix/1/2]
        message:
          type: string
          examples: ['must be a number, got string']

    # ---------------------------------------------------------------- units
    LengthUnit:
      type: string
      enum: [m, mm]
    AngleUnit:
      type: string
      enum: [rad, deg]
    Units:
      type: object
      description: Default units of the poses a session receives.
      properties:
        length:
          allOf: [{$ref: '#/components/schemas/LengthUnit'}]
          default: m
        angle:
          allOf: [{$ref: '#/components/schemas/AngleUnit'}]
          default: rad

    # ---------------------------------------------------------------- poses (input)
    Vector3:
      type: array
      items: {type: number}
      minItems: 3
      maxItems: 3
    Matrix4:
      type: array
      description: >-
        4x4 homogeneous transform, row-major: `[[r00,r01,r02,tx],[r10,r11,r12,ty],[r20,r21,r22,tz],[0,0,0,1]]`.
      items:
        type: array
        items: {type: number}
        minItems: 4
        maxItems: 4
      minItems: 4
      maxItems: 4
    QuaternionObject:
      type: object
      description: Hamilton unit quaternion, `w` the scalar part.
      required: [w, x, y, z]
      additionalProperties: false
      properties:
        w: {type: number}
        x: {type: number}
        y: {type: number}
        z: {type: number}
    LengthUnitOverride:
      allOf: [{$ref: '#/components/schemas/LengthUnit'}]
      description: >-
        Unit of this pose's translation (or the matrix's last column); overrides the session's
        `units.length`.
    AngleUnitOverride:
      allOf: [{$ref: '#/components/schemas/AngleUnit'}]
      description: >-
        Unit of this pose's `rotation_vector` or `euler.angles` (no effect on the other forms);
        overrides the session's `units.angle`.
    Pose:
      description: >-
        A rigid transform, in exactly one of these forms (exactly one rotation field). Unknown fields
        are rejected.
      oneOf:
        - $ref: '#/components/schemas/MatrixPose'
        - $ref: '#/components/schemas/QuaternionPose'
        - $ref: '#/components/schemas/QuaternionWxyzPose'
        - $ref: '#/components/schemas/QuaternionXyzwPose'
        - $ref: '#/components/schemas/RotationVectorPose'
        - $ref: '#/components/schemas/EulerPose'
        - $ref: '#/components/schemas/VendorPose'
    MatrixPose:
      type: object
      description: >-
        A 4x4 matrix. Its rotation block must have max |RᵀR − I| within the pose tolerance (default
        1e-3) and a positive determinant, its last row `[0,0,0,1]` within it; the rotation served is
        the block's polar factor (the nearest rotation), and a repair is reported in the
        diagnostics. `translation` must not be given (the last column is the translation).
      required: [matrix]
      additionalProperties: false
      properties:
        matrix: {$ref: '#/components/schemas/Matrix4'}
        length_unit: {$ref: '#/components/schemas/LengthUnitOverride'}
        angle_unit: {$ref: '#/components/schemas/AngleUnitOverride'}
      examples:
        - matrix: [[1, 0, 0, 0.4], [0, -1, 0, -0.1], [0, 0, -1, 0.3], [0, 0, 0, 1]]
    QuaternionPose:
      type: object
      description: >-
        Translation and a Hamilton unit quaternion as an object (norm within the pose tolerance,
        default 1e-3, of 1; normalised).
      required: [translation, quaternion]
      additionalProperties: false
      properties:
        translation: {$ref: '#/components/schemas/Vector3'}
        quaternion: {$ref: '#/components/schemas/QuaternionObject'}
        length_unit: {$ref: '#/components/schemas/LengthUnitOverride'}
        angle_unit: {$ref: '#/components/schemas/AngleUnitOverride'}
      examples:
        - translation: [0.02, -0.01, 0.48]
          quaternion: {w: 1, x: 0, y: 0, z: 0}
    QuaternionWxyzPose:
      type: object
      description: Translation and a Hamilton unit quaternion as `[w, x, y, z]` (scalar first).
      required: [translation, quaternion_wxyz]
      additionalProperties: false
      properties:
        translation: {$ref: '#/components/schemas/Vector3'}
        quaternion_wxyz:
          type: array
          items: {type: number}
          minItems: 4
          maxItems: 4
        length_unit: {$ref: '#/components/schemas/LengthUnitOverride'}
        angle_unit: {$ref: '#/components/schemas/AngleUnitOverride'}
    QuaternionXyzwPose:
      type: object
      description: >-
        Translation and a Hamilton unit quaternion as `[x, y, z, w]` (scalar last, as ROS and Eigen's
        `coeffs()` write it).
      required: [translation, quaternion_xyzw]
      additionalProperties: false
      properties:
        translation: {$ref: '#/components/schemas/Vector3'}
        quaternion_xyzw:
          type: array
          items: {type: number}
          minItems: 4
          maxItems: 4
        length_unit: {$ref: '#/components/schemas/LengthUnitOverride'}
        angle_unit: {$ref: '#/components/schemas/AngleUnitOverride'}
    RotationVectorPose:
      type: object
      description: >-
        Translation and a rotation vector (axis times angle, the angle in the pose's angle unit).
      required: [translation, rotation_vector]
      additionalProperties: false
      properties:
        translation: {$ref: '#/components/schemas/Vector3'}
        rotation_vector: {$ref: '#/components/schemas/Vector3'}
        length_unit: {$ref: '#/components/schemas/LengthUnitOverride'}
        angle_unit: {$ref: '#/components/schemas/AngleUnitOverride'}
    EulerPose:
      type: object
      description: Translation and Euler angles.
      required: [translation, euler]
      additionalProperties: false
      properties:
        translation: {$ref: '#/components/schemas/Vector3'}
        euler: {$ref: '#/components/schemas/Euler'}
        length_unit: {$ref: '#/components/schemas/LengthUnitOverride'}
        angle_unit: {$ref: '#/components/schemas/AngleUnitOverride'}
      examples:
        - translation: [412, -133, 305]
          euler: {sequence: ZYX, angles: [90, 0, 180]}
          length_unit: mm
          angle_unit: deg
    Euler:
      type: object
      required: [sequence, angles]
      additionalProperties: false
      properties:
        sequence:
          type: string
          pattern: '^(?:[XYZ]{3}|[xyz]{3})$'
          description: >-
            Three axis letters, neighbouring letters different (Tait-Bryan such as `ZYX` or proper
            Euler such as `ZXZ`). Upper case = intrinsic (rotating axes), lower case = extrinsic
            (fixed axes). `ZYX` means `R = Rz(a) Ry(b) Rx(c)`; `xyz` is the same rotation as `ZYX`
            with the angles reversed.
          examples: [ZYX, xyz, ZXZ]
        angles:
          allOf: [{$ref: '#/components/schemas/Vector3'}]
          description: '`[a, b, c]` for the three letters in order, in the pose''s angle unit.'
    VendorPose:
      type: object
      description: |
        A robot controller's native pose. The format fixes its own units, so `length_unit` and
        `angle_unit` are rejected here.

        | format    | values                    | units            | rotation                               |
        |-----------|---------------------------|------------------|----------------------------------------|
        | `ur`      | `[x, y, z, rx, ry, rz]`   | metres, radians  | rotation vector (axis * angle)         |
        | `kuka`    | `[X, Y, Z, A, B, C]`      | mm, degrees      | `R = Rz(A) Ry(B) Rx(C)`                |
        | `abb`     | `[x, y, z, q1, q2, q3, q4]` | mm             | unit quaternion, scalar first (q1 = w) |
        | `fanuc`   | `[X, Y, Z, W, P, R]`      | mm, degrees      | `R = Rz(R) Ry(P) Rx(W)`                |
        | `yaskawa` | `[X, Y, Z, Rx, Ry, Rz]`   | mm, degrees      | `R = Rz(Rz) Ry(Ry) Rx(Rx)`             |
      required: [format, values]
      additionalProperties: false
      properties:
        format:
          type: string
          enum: [ur, kuka, abb, fanuc, yaskawa]
        values:
          type: array
          items: {type: number}
          minItems: 6
          maxItems: 7
      allOf:
        - if:
            properties: {format: {const: abb}}
          then:
            properties: {values: {minItems: 7, maxItems: 7}}
          else:
            properties: {values: {minItems: 6, maxItems: 6}}
      examples:
        - {format: ur, values: [0.412, -0.133, 0.305, 2.221, -2.221, 0.0]}
        - {format: kuka, values: [412.0, -133.0, 305.0, 90.0, 0.0, 180.0]}
        - {format: abb, values: [412.0, -133.0, 305.0, 0.0, 0.7071068, 0.7071068, 0.0]}

    # ---------------------------------------------------------------- guidance
    AccuracyTarget:
      type: [object, 'null']
      description: 1σ totals of X (sqrt of the trace of the rotation / translation covariance).
      required: [rotation_deg, translation]
      additionalProperties: false
      properties:
        rotation_deg: {type: number, exclusiveMinimum: 0}
        translation: {type: number, exclusiveMinimum: 0, description: In the session's length unit.}
    ViewSettings:
      type: object
      description: >-
        Where suggested stops keep the target in view. Off-axis: angle between the optical axis
        (+z of the camera) and the ray to the target origin; tilt: angle between the lines of the
        optical axis and the target's z axis (0–90°); distance: camera to target origin.
      additionalProperties: false
      properties:
        max_off_axis_deg: {type: number, default: 20}
        max_tilt_deg: {type: number, default: 40}
        distance:
          type: [array, 'null']
          items: {type: number}
          minItems: 2
          maxItems: 2
          description: '[min, max] in the session''s unit; null: 0.8–1.25× the median of the stops.'
        max_roll_deg:
          type: [number, 'null']
          description: 'Roll about the optical axis relative to the first stop; null: free.'
    Workspace:
      type: [object, 'null']
      description: Box for the flange position in the base frame, in the session's unit.
      required: [min, max]
      additionalProperties: false
      properties:
        min: {type: array, items: {type: number}, minItems: 3, maxItems: 3}
        max: {type: array, items: {type: number}, minItems: 3, maxItems: 3}
    Drift:
      type: object
      description: >-
        From the verifications of the latest solve: one drifted verdict makes it `suspected`, a
        second in a row `drifted` (until a new solve); a consistent one resets `suspected`.
      required: [state, since]
      properties:
        state: {type: string, enum: [none, suspected, drifted]}
        since: {type: [string, 'null'], format: date-time}
    UncertaintyTotals:
      type: [object, 'null']
      required: [rotation_deg, translation]
      properties:
        rotation_deg:
          type: object
          required: [total]
          properties: {total: {type: number}}
        translation:
          type: object
          required: [total, unit]
          properties:
            total: {type: number}
            unit: {$ref: '#/components/schemas/LengthUnit'}
    SuggestedPose:
      type: object
      required: [matrix]
      description: >-
        4x4 matrix, translation in the session's unit; the robot pose also carries the session's
        `robot_format` form under its name (e.g. `"kuka": [X, Y, Z, A, B, C]`).
      properties:
        matrix: {type: array, items: {type: array, items: {type: number}}}
      additionalProperties: {type: array, items: {type: number}}
    Suggestions:
      type: object
      required: [suggestions, current_uncertainty, target, converged, plan]
      properties:
        suggestions:
          type: array
          items:
            type: object
            required: [robot, camera_expected, predicted_uncertainty]
            properties:
              robot: {$ref: '#/components/schemas/SuggestedPose'}
              camera_expected: {$ref: '#/components/schemas/SuggestedPose'}
              predicted_uncertainty: {$ref: '#/components/schemas/UncertaintyTotals'}
        current_uncertainty: {$ref: '#/components/schemas/UncertaintyTotals'}
        target: {$ref: '#/components/schemas/AccuracyTarget'}
        converged: {type: boolean}
        plan: {type: string, enum: [ranked, default]}
        out_of_view: {type: integer, description: POST only, candidates left out.}
    Verification:
      type: object
      required: [index, solve_number, verdict, rotation_deg, translation, unit, mahalanobis, p_value]
      properties:
        index: {type: integer, minimum: 0}
        id: {type: [string, 'null']}
        solve_number: {type: integer, description: The solve it was tested against.}
        verdict: {type: string, enum: [consistent, drifted]}
        rotation_deg: {type: number, description: Angle between measured and predicted camera rotation.}
        translation: {type: number, description: Distance between measured and predicted camera translation.}
        unit: {$ref: '#/components/schemas/LengthUnit'}
        mahalanobis: {type: number, description: Squared Mahalanobis distance of the camera error (χ², 6 dof).}
        p_value: {type: number}
        alpha: {type: number}
        created_at: {type: string, format: date-time}
        robot: {description: In the list only, the robot pose as received.}
        camera: {description: In the list only, the camera pose as received.}
    VerificationList:
      type: object
      required: [verifications, next_cursor]
      properties:
        verifications:
          type: array
          items: {$ref: '#/components/schemas/Verification'}
        next_cursor:
          $ref: '#/components/schemas/NextCursor'

    # ---------------------------------------------------------------- pairs
    Pair:
      type: object
      description: One robot stop. Unknown fields are rejected.
      required: [robot, camera]
      additionalProperties: false
      properties:
        robot:
          allOf: [{$ref: '#/components/schemas/Pose'}]
          description: '`T_base_flange`: the flange (or TCP) in the robot base frame.'
        camera:
          allOf: [{$ref: '#/components/schemas/Pose'}]
          description: '`T_cam_target`: the calibration target in the camera frame.'
        id:
          type: string
          minLength: 1
          description: >-
            The client's key for this stop, unique within the session, at most 256 bytes (UTF-8;
            `422` beyond). A pair whose id the session already holds with the same poses is
            acknowledged as a duplicate and not stored twice; with other poses it is a `409`
            `conflict`.
        timestamp:
          type: [string, number]
          description: The client's time of the stop (kept as given; not interpreted).
    PairBatch:
      type: object
      description: Pairs stored atomically, all or none.
      required: [pairs]
      additionalProperties: false
      properties:
        pairs:
          type: array
          items: {$ref: '#/components/schemas/Pair'}
    StreamSample:
      type: object
      description: One timed pose of a stream. Unknown fields are rejected.
      required: [t, pose]
      additionalProperties: false
      properties:
        t:
          type: number
          description: >-
            Seconds on the sender's clock (any epoch; both streams' clocks may differ by an offset
            the solve estimates). One sample per time in a stream.
        pose:
          allOf: [{$ref: '#/components/schemas/Pose'}]
          description: >-
            Robot stream: `T_base_flange`. Camera stream: `T_cam_target`. In the session's units.
    StreamSampleBatch:
      type: object
      description: Samples of one stream stored atomically, all or none.
      required: [samples]
      additionalProperties: false
      properties:
        samples:
          type: array
          items: {$ref: '#/components/schemas/StreamSample'}
    StoredStreamSample:
      type: object
      required: [index, t, pose, received_at, canonical]
      properties:
        index: {type: integer, minimum: 0, description: Arrival order within the stream.}
        t: {type: number}
        pose: {description: The pose as received.}
        received_at: {type: string, format: date-time}
        canonical:
          $ref: '#/components/schemas/CanonicalPose'
    StreamSampleList:
      type: object
      required: [samples, next_cursor]
      properties:
        samples:
          type: array
          items: {$ref: '#/components/schemas/StoredStreamSample'}
        next_cursor:
          $ref: '#/components/schemas/NextCursor'
    StreamSummary:
      type: object
      required: [samples, first_t, last_t, rate_hz]
      properties:
        samples: {type: integer, minimum: 0}
        first_t: {type: [number, 'null']}
        last_t: {type: [number, 'null']}
        rate_hz: {type: [number, 'null'], description: Mean sample rate over the span.}
    TimeOffset:
      type: object
      description: >-
        The clock offset δ between the streams: robot time = camera time + δ (seconds). `sd` is its
        standard deviation; `estimated` is false when the session fixed it (`time_offset_s`).
      required: [seconds, sd, estimated]
      properties:
        seconds: {type: number}
        sd: {type: number, minimum: 0}
        estimated: {type: boolean}
    StreamCounts:
      type: object
      description: >-
        Samples in each stream, and the camera samples the solve used: those where the robot pose
        can be interpolated with confidence (robot samples on both sides within `max_robot_gap_s`,
        moderate angular speed and acceleration), at most `max_samples`, chosen for rotation-axis
        diversity.
      required: [robot_samples, camera_samples, used]
      properties:
        robot_samples: {type: integer, minimum: 0}
        camera_samples: {type: integer, minimum: 0}
        used: {type: integer, minimum: 0}
    StreamSettings:
      type: object
      description: A stream session's settings and sample counts.
      required: [robot_samples, camera_samples, time_offset_s, max_offset_s, max_robot_gap_s, max_samples]
      properties:
        robot_samples: {type: integer, minimum: 0}
        camera_samples: {type: integer, minimum: 0}
        time_offset_s: {type: [number, 'null'], description: The fixed δ, or null when estimated.}
        max_offset_s: {type: number}
        max_robot_gap_s: {type: number}
        max_samples: {type: integer}
    StreamLimits:
      type: object
      additionalProperties: false
      properties:
        max_offset_s:
          type: number
          minimum: 0.001
          maximum: 10
          default: 1
          description: >-
            The offset search range, ± seconds. A fitted offset outside it is never served: the
            solve is refused as degenerate (409 not-ready), the streams agreeing on no offset
            within it.
        max_robot_gap_s:
          type: number
          minimum: 0.0001
          maximum: 1
          description: >-
            A camera sample is used only when robot samples lie on both sides of its time within
            this gap.
        max_samples:
          type: integer
          minimum: 10
          maximum: 5000
          default: 300
          description: The most camera samples a solve uses, chosen for rotation-axis diversity.
    StreamView:
      type: object
      required: [robot, camera, time_offset, angular_speed]
      properties:
        robot: {$ref: '#/components/schemas/StreamSummary'}
        camera: {$ref: '#/components/schemas/StreamSummary'}
        time_offset:
          oneOf:
            - $ref: '#/components/schemas/TimeOffset'
            - type: 'null'
        angular_speed:
          type: object
          required: [t0, robot, camera]
          properties:
            t0: {type: number, description: The robot clock's origin of the curves' times.}
            robot:
              type: array
              items: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
              description: '[t - t0, rad/s] pairs.'
            camera:
              type: array
              items: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
              description: '[t + δ - t0, rad/s] pairs: the camera on the robot clock.'
    IngestResult:
      type: object
      description: Outcome of a JSON pose request (one pair or a batch).
      required: [accepted, duplicates, indices, session]
      properties:
        accepted:
          type: integer
          minimum: 0
          description: Pairs stored by this request.
        duplicates:
          type: integer
          minimum: 0
          description: Pairs acknowledged as duplicates (their id was already held), not stored.
        indices:
          type: array
          description: >-
            One index per pair of the request, in request order: the index assigned, or for a
            duplicate the index its id already has.
          items: {type: integer, minimum: 0}
        session:
          allOf: [{$ref: '#/components/schemas/SessionBrief'}]
          description: The session's status after the request.
    NdjsonLineResult:
      description: The result of one NDJSON line.
      oneOf:
        - type: object
          title: stored
          required: [line, index]
          properties:
            line:
              type: integer
              minimum: 1
              description: 1-based line number in the request body (blank lines count).
            index:
              type: integer
              minimum: 0
              description: The index assigned (or, for a duplicate, the index its id already has).
            duplicate:
              type: boolean
              description: True when the line's id was already held and nothing was stored.
        - type: object
          title: rejected
          required: [line, errors]
          properties:
            line:
              type: integer
              minimum: 1
            errors:
              type: array
              description: >-
                Why the line was rejected; paths are relative to the line's pair (`""` with
                "invalid JSON at byte N: ..." when the line is not JSON).
              items: {$ref: '#/components/schemas/FieldError'}
    NdjsonIngestResult:
      type: object
      description: Outcome of an NDJSON pose request, line by line.
      required: [accepted, duplicates, rejected, lines, session]
      properties:
        accepted:
          type: integer
          minimum: 0
          description: Lines stored.
        duplicates:
          type: integer
          minimum: 0
          description: Lines acknowledged as duplicates, not stored.
        rejected:
          type: integer
          minimum: 0
          description: Invalid lines, not stored.
        rejected_unlisted:
          type: integer
          minimum: 1
          description: >-
            Present when more than 100 lines were rejected: those beyond the first 100, which
            `lines` leaves out.
        lines:
          type: array
          description: One result per non-blank line, in order.
          items: {$ref: '#/components/schemas/NdjsonLineResult'}
        session:
          $ref: '#/components/schemas/SessionBrief'
    CanonicalPose:
      type: object
      required: [matrix]
      properties:
        matrix:
          allOf: [{$ref: '#/components/schemas/Matrix4'}]
          description: The pose as a 4x4 matrix, translation in metres (whatever the input's units).
    StoredPair:
      type: object
      required: [index, id, robot, camera, excluded, received_at, canonical]
      properties:
        index:
          type: integer
          minimum: 0
          description: 0-based arrival order within the session; dense, never reused.
        id:
          type: [string, 'null']
          description: The client's id, or null when the pair had none.
        robot:
          allOf: [{$ref: '#/components/schemas/Pose'}]
          description: The robot pose exactly as received.
        camera:
          allOf: [{$ref: '#/components/schemas/Pose'}]
          description: The camera pose exactly as received.
        timestamp:
          type: [string, number]
          description: The client's timestamp, when it sent one.
        excluded:
          type: boolean
          description: Left out of solves (see `PATCH /v1/sessions/{id}/poses/{index}`).
        received_at:
          type: string
          format: date-time
        canonical:
          type: object
          description: Both poses as the daemon understood them (`robot` = `T_base_flange`, `camera` = `T_cam_target`).
          required: [robot, camera]
          properties:
            robot: {$ref: '#/components/schemas/CanonicalPose'}
            camera: {$ref: '#/components/schemas/CanonicalPose'}
    PairList:
      type: object
      required: [pairs, next_cursor]
      properties:
        pairs:
          type: array
          items: {$ref: '#/components/schemas/StoredPair'}
        next_cursor:
          $ref: '#/components/schemas/NextCursor'
    PairPatch:
      type: object
      required: [excluded]
      additionalProperties: false
      properties:
        excluded:
          type: boolean

    # ---------------------------------------------------------------- sessions
    Configuration:
      type: string
      enum: [eye_in_hand, eye_to_hand]
      description: >-
        `eye_in_hand`: camera on the flange, X = `T_flange_cam`, Y = `T_base_target`.
        `eye_to_hand`: camera fixed, target on the flange, X = `T_base_cam`, Y = `T_flange_target`.
    Pairing:
      type: string
      enum: [all, consecutive, stream]
      description: >-
        Which stop pairs (i < j) form motions; `all` (as OpenCV does) or `(i, i+1)` only. `stream`:
        the session takes two unsynchronised streams of timed samples instead of pairs
        (`.../streams/{stream}`), time-aligned by the solve; the camera samples it uses form all
        pairs.
    Method:
      type: string
      enum: [idq, cdq, tsai, park]
      description: >-
        `idq` improved dual quaternion (default), `cdq` classical dual quaternion (Daniilidis),
        `tsai` Tsai-Lenz, `park` Park-Martin.
    TranslationNorm:
      type: string
      enum: [linf, l2]
      description: Norm of IDQ's translation step, L∞ (exact, by linear programming) or L2.
    SolverSettings:
      type: object
      additionalProperties: false
      properties:
        method:
          allOf: [{$ref: '#/components/schemas/Method'}]
          default: idq
        translation_norm:
          allOf: [{$ref: '#/components/schemas/TranslationNorm'}]
          default: linf
        refine:
          type: boolean
          default: false
          description: Refine by nonlinear least squares over all pose residuals (gives `uncertainty`).
        noise:
          allOf: [{$ref: '#/components/schemas/NoiseSetting'}]
          default: auto
    AutoSolveSettings:
      type: object
      additionalProperties: false
      properties:
        enabled:
          type: boolean
          default: true
          description: Solve in the background after each accepted batch once the session is ready.
        min_rotation_deg:
          type: number
          minimum: 0
          maximum: 180
          default: 5
          description: Motions that rotate less than this carry no rotation information and are ignored.
        min_axis_angle_deg:
          type: number
          minimum: 0
          maximum: 180
          default: 10
          description: >-
            A session is ready once two usable motions have rotation axes at least this far apart.
    SessionCreate:
      type: object
      description: Unknown fields are rejected (`422`).
      required: [configuration]
      additionalProperties: false
      properties:
        name:
          type: string
          maxLength: 200
          default: ''
          description: A label for people.
        configuration:
          $ref: '#/components/schemas/Configuration'
        units:
          $ref: '#/components/schemas/Units'
        pairing:
          allOf: [{$ref: '#/components/schemas/Pairing'}]
          default: all
        frames:
          $ref: '#/components/schemas/Frames'
        solver:
          $ref: '#/components/schemas/SolverSettings'
        auto_solve:
          $ref: '#/components/schemas/AutoSolveSettings'
        target:
          $ref: '#/components/schemas/AccuracyTarget'
        view:
          $ref: '#/components/schemas/ViewSettings'
        workspace:
          $ref: '#/components/schemas/Workspace'
        robot_format:
          type: [string, 'null']
          enum: [ur, kuka, abb, fanuc, yaskawa, null]
          description: The controller's pose format; suggestions carry the robot pose in it too.
        verification_alpha:
          type: number
          exclusiveMinimum: 0
          maximum: 0.5
          default: 0.01
          description: Level of the verification χ² test (a drifted verdict when p < alpha).
        constraints:
          $ref: '#/components/schemas/Constraints'
        time_offset_s:
          type: number
          minimum: -10
          maximum: 10
          description: >-
            Stream sessions only: fixes the clock offset δ (robot time = camera time + δ, seconds)
            instead of estimating it.
        stream:
          allOf: [{$ref: '#/components/schemas/StreamLimits'}]
          description: Stream sessions only.
    Constraints:
      type: object
      description: >-
        Four-axis robots (SCARA, palletisers): when every robot rotation is about one axis k, the
        data determine X except its translation along k (see `Observability`). One measured offset
        along k, in the session's length unit, completes X: X's own
        (`x_translation_along_axis`, `k_X · t_X`), or Y's (`y_translation_along_axis`, `k_Y · t_Y`:
        eye-in-hand the target's offset along k in the base frame, eye-to-hand its offset on the
        flange). At most one; `{}` for none. Ignored, with a warning, for six-axis data.
      additionalProperties: false
      maxProperties: 1
      properties:
        x_translation_along_axis: {type: number}
        y_translation_along_axis: {type: number}
    Observability:
      type: object
      description: >-
        What the data determine of X. Six-axis data: `{"complete": true}`. Four-axis data (every
        usable motion rotates about one axis, the robot translated in two directions orthogonal to
        it): without a constraint `complete` is false, `unobservable` names
        `X.translation_along_axis` (served as 0), with `axis` k in X's parent frame (the flange
        eye-in-hand, the base eye-to-hand; unit, `kz ≥ 0`), `y_axis` the same direction in Y's
        parent frame, and the `reason`; with a constraint `complete` is true and `constraint`
        echoes it.
      required: [complete]
      properties:
        complete: {type: boolean}
        unobservable:
          type: array
          items: {type: string, enum: [X.translation_along_axis]}
        axis:
          type: array
          items: {type: number}
          minItems: 3
          maxItems: 3
        y_axis:
          type: array
          items: {type: number}
          minItems: 3
          maxItems: 3
        reason: {type: string}
        constraint: {$ref: '#/components/schemas/Constraints'}
    Frames:
      type: object
      additionalProperties: false
      description: >-
        The cell's frame names, for the exports (`?format=ros|urdf|opencv`): X is flange -> camera
        eye-in-hand, base -> camera eye-to-hand. 1 to 100 characters without white space, quotes,
        backslashes, `<`, `>` or `&`; absent keys keep their defaults. The calibration document
        carries the frames of its solve.
      properties:
        base: {type: string, default: base_link}
        flange: {type: string, default: tool0}
        camera: {type: string, default: camera_optical_frame}
        target: {type: string, default: target}
    SessionState:
      type: string
      enum: [collecting, ready, solving, solved, degenerate, failed, inconsistent]
      description: >-
        `collecting`: not enough usable motions yet; `ready`: solvable, not solved yet; `solving`: a
        solve runs; `solved`: the latest solve succeeded; `degenerate`: the motions cannot determine
        X (e.g. all rotations about one axis and the robot moved in only one horizontal direction;
        `state_reason` says what to do); `failed`: the latest solve failed for another reason
        (`state_reason` says which, e.g. it could not be stored on a full disk). A session is never
        left `solving` without a solve running (after a restart, the catch-up solves it again);
        `inconsistent`: the solve was refused because robot and camera disagree on the length unit
        (the median ratio of the motions' screw pitches is near 10, 100 or 1000 or an inverse;
        `state_reason` names the likely mistake, e.g. "camera translations look like millimetres
        while the robot's are metres: declare units.length").
    Readiness:
      type: object
      required: [ready, reason]
      properties:
        ready:
          type: boolean
        reason:
          type: string
          description: >-
            Why the session is or is not ready, for a person
            (e.g. "needs 2 more usable motions", "all rotations are about one axis: rotate the tool
            about a second axis").
    Session:
      type: object
      description: A session's settings and live status.
      required:
        - id
        - name
        - configuration
        - units
        - pairing
        - solver
        - auto_solve
        - pose_count
        - motion_count
        - usable_motion_count
        - state
        - state_reason
        - readiness
        - latest_solve
        - revision
        - created_at
        - updated_at
      properties:
        id:
          type: string
          description: Server-generated, URL-safe.
          examples: [k3v7q2m9x4p8t6wa]
        name:
          type: string
        configuration:
          $ref: '#/components/schemas/Configuration'
        units:
          type: object
          required: [length, angle]
          properties:
            length: {$ref: '#/components/schemas/LengthUnit'}
            angle: {$ref: '#/components/schemas/AngleUnit'}
        pairing:
          $ref: '#/components/schemas/Pairing'
        frames:
          $ref: '#/components/schemas/Frames'
        solver:
          type: object
          required: [method, translation_norm, refine, noise]
          properties:
            method: {$ref: '#/components/schemas/Method'}
            translation_norm: {$ref: '#/components/schemas/TranslationNorm'}
            refine: {type: boolean}
            noise: {$ref: '#/components/schemas/NoiseSetting'}
        constraints:
          $ref: '#/components/schemas/Constraints'
        auto_solve:
          type: object
          required: [enabled, min_rotation_deg, min_axis_angle_deg]
          properties:
            enabled: {type: boolean}
            min_rotation_deg: {type: number}
            min_axis_angle_deg: {type: number}
        pose_count:
          type: integer
          minimum: 0
          description: Pairs stored, excluded ones included.
        excluded_count:
          type: integer
          minimum: 0
          description: Pairs excluded from solves.
        motion_count:
          type: integer
          minimum: 0
          description: Motions the pairing forms from the non-excluded pairs.
        usable_motion_count:
          type: integer
          minimum: 0
          description: Motions that rotate at least `auto_solve.min_rotation_deg`.
        state:
          $ref: '#/components/schemas/SessionState'
        state_reason:
          type: string
          description: Why the state is what it is, for a person.
        readiness:
          $ref: '#/components/schemas/Readiness'
        diagnostics:
          $ref: '#/components/schemas/SessionDiagnostics'
        latest_solve:
          description: Summary of the latest solve, or null before the first.
          oneOf:
            - $ref: '#/components/schemas/SolveSummary'
            - type: 'null'
        solve_count:
          type: integer
          minimum: 0
          description: Solves stored; the latest solve's number.
        revision:
          type: integer
          minimum: 1
          description: Grows by one on every change to the session, its pairs or its solves (the ETag).
        created_at:
          type: string
          format: date-time
        updated_at:
          type: string
          format: date-time
        target:
          $ref: '#/components/schemas/AccuracyTarget'
        view:
          $ref: '#/components/schemas/ViewSettings'
        workspace:
          $ref: '#/components/schemas/Workspace'
        robot_format:
          type: [string, 'null']
          enum: [ur, kuka, abb, fanuc, yaskawa, null]
          description: The controller's pose format; suggestions carry the robot pose in it too.
        verification_alpha:
          type: number
          exclusiveMinimum: 0
          maximum: 0.5
          default: 0.01
          description: Level of the verification χ² test (a drifted verdict when p < alpha).
        drift:
          $ref: '#/components/schemas/Drift'
        converged:
          type: boolean
          description: >-
            The latest solve's reported uncertainty is within `target`; `state_reason` then says
            "target reached after N stops". Before, a solved session's `readiness.reason` says
            "about N more stops to reach the target".
        stream:
          allOf: [{$ref: '#/components/schemas/StreamSettings'}]
          description: >-
            Stream sessions only (`pairing: stream`); their `pose_count` is the camera samples
            stored.
    SessionDiagnostics:
      type: object
      description: The current pairs' motion diagnostics (as in the calibration document), live.
      properties:
        conditioning: {type: number}
        max_axis_angle_deg: {type: number}
        translation_rank_sv: {type: number}
        repaired_poses: {$ref: '#/components/schemas/PoseRepairs'}
        warnings:
          type: array
          items: {type: string}
    PoseRepairs:
      type: object
      required: [count, max_deviation]
      description: >-
        The included poses whose rotation intake projected onto the nearest rotation (deviations
        above 1e-9), and the largest deviation: max |RᵀR − I| of a matrix, | ‖q‖ − 1 | of a
        quaternion.
      properties:
        count: {type: integer, minimum: 0}
        max_deviation: {type: number, minimum: 0}
    SessionBrief:
      type: object
      description: The short status a pose post answers with; `GET /v1/sessions/{id}` has the full one.
      required: [id, pose_count, state, state_reason, revision]
      properties:
        id: {type: string}
        pose_count: {type: integer, minimum: 0}
        state: {$ref: '#/components/schemas/SessionState'}
        state_reason: {type: string}
        revision: {type: integer, minimum: 1}
        robot_samples: {type: integer, minimum: 0, description: Stream sessions only.}
        camera_samples: {type: integer, minimum: 0, description: Stream sessions only.}
    SessionList:
      type: object
      required: [sessions, next_cursor]
      properties:
        sessions:
          type: array
          items: {$ref: '#/components/schemas/Session'}
        next_cursor:
          $ref: '#/components/schemas/NextCursor'
    NextCursor:
      type: [string, 'null']
      description: Pass as `?cursor=` to get the next page; null on the last page.

    # ---------------------------------------------------------------- solves
    SolveRequest:
      type: object
      description: >-
        Overrides of the session's solver settings for this solve; every field optional, unknown
        fields rejected.
      additionalProperties: false
      properties:
        method: {$ref: '#/components/schemas/Method'}
        translation_norm: {$ref: '#/components/schemas/TranslationNorm'}
        refine: {type: boolean}
        noise:
          allOf: [{$ref: '#/components/schemas/NoiseSetting'}]
          description: Replaces the session's noise setting for this solve.
        constraints:
          allOf: [{$ref: '#/components/schemas/Constraints'}]
          description: Replaces the session's constraints for this solve (`{}` removes them).
    SolveTrigger:
      type: string
      enum: [auto, manual]
      description: '`auto`: scheduled by auto-solve; `manual`: `POST /v1/sessions/{id}/solve`.'
    SolveSummary:
      type: object
      description: >-
        One entry of the history: who triggered it and the headline figures of its calibration
        document (the full document is at `GET /v1/sessions/{id}/solves/{n}`). The figures are
        absent when the solve stored no calibration.
      required: [number, trigger, method, created_at]
      properties:
        number:
          type: integer
          minimum: 1
          description: 1-based within the session, in the order solves were stored.
        trigger:
          $ref: '#/components/schemas/SolveTrigger'
        method:
          $ref: '#/components/schemas/Method'
        created_at:
          type: string
          format: date-time
        read_revision:
          type: integer
          minimum: 0
          description: The session revision the solve read its pairs at (0 for solves stored before schema version 4).
        stale:
          type: boolean
          description: >-
            The session's pairs changed while the solve ran: kept in the history, never the
            latest calibration (the session was solved again).
        X:
          $ref: '#/components/schemas/Transform'
        pose_count:
          type: integer
          minimum: 0
        motions_used:
          type: integer
          minimum: 0
        translation_norm:
          oneOf:
            - $ref: '#/components/schemas/TranslationNorm'
            - type: 'null'
        duration_ms:
          type: number
          minimum: 0
        residuals:
          type: object
          description: The summary statistics of the calibration's `residuals` (no per-pose lists).
          properties:
            rotation_deg: {$ref: '#/components/schemas/StatDeg'}
            translation: {$ref: '#/components/schemas/StatLength'}
            pose_rotation_deg: {$ref: '#/components/schemas/StatDeg'}
            pose_translation: {$ref: '#/components/schemas/StatLength'}
            linf: {type: [number, 'null']}
    SolveList:
      type: object
      required: [solves, next_cursor]
      properties:
        solves:
          type: array
          description: Newest first.
          items: {$ref: '#/components/schemas/SolveSummary'}
        next_cursor:
          $ref: '#/components/schemas/NextCursor'
    Solve:
      description: >-
        One solve of the history, with its options and full calibration document - or, for a
        solve older than the session's newest `keep_solve_documents` (daemon setting, 20), only
        its summary and `pruned: true` (the latest calibration is never pruned).
      allOf:
        - $ref: '#/components/schemas/SolveSummary'
        - type: object
          required: [options]
          properties:
            pruned:
              type: boolean
              description: >-
                Only the summary of this solve is kept: `calibration` is absent. The history
                lists it as before.
            options:
              type: object
              description: >-
                The options the solve ran with (the session's solver settings with the request's
                overrides).
              properties:
                method: {$ref: '#/components/schemas/Method'}
                translation_norm: {$ref: '#/components/schemas/TranslationNorm'}
                refine: {type: boolean}
            calibration:
              $ref: '#/components/schemas/Calibration'

    # ---------------------------------------------------------------- calibration document
    Transform:
      type: object
      description: A rigid transform in every output form at once; lengths in `length_unit`.
      required: [matrix, translation, quaternion, rotation_vector, length_unit]
      properties:
        matrix: {$ref: '#/components/schemas/Matrix4'}
        translation: {$ref: '#/components/schemas/Vector3'}
        quaternion:
          allOf: [{$ref: '#/components/schemas/QuaternionObject'}]
          description: Hamilton, scalar first, `w >= 0`.
        rotation_vector:
          allOf: [{$ref: '#/components/schemas/Vector3'}]
          description: Axis times angle, radians.
        length_unit: {$ref: '#/components/schemas/LengthUnit'}
    StatDeg:
      type: object
      description: Statistics of angles in degrees.
      required: [rms, mean, max]
      properties:
        rms: {type: number}
        mean: {type: number}
        max: {type: number}
    StatLength:
      type: object
      description: Statistics of lengths in `unit`.
      required: [rms, mean, max, unit]
      properties:
        rms: {type: number}
        mean: {type: number}
        max: {type: number}
        unit: {$ref: '#/components/schemas/LengthUnit'}
    ResidualSummary:
      type: object
      description: >-
        `rotation_deg` / `translation`: residuals of `A X = X B` over the motions used;
        `pose_rotation_deg` / `pose_translation`: per-pose consistency (how far each stop's
        `G_i X C_i` (eye-in-hand) or `inv(G_i) X C_i` (eye-to-hand) is from `Y`).
      required: [rotation_deg, translation]
      properties:
        rotation_deg: {$ref: '#/components/schemas/StatDeg'}
        translation: {$ref: '#/components/schemas/StatLength'}
        pose_rotation_deg: {$ref: '#/components/schemas/StatDeg'}
        pose_translation: {$ref: '#/components/schemas/StatLength'}
    Residuals:
      allOf:
        - $ref: '#/components/schemas/ResidualSummary'
        - type: object
          required: [linf, per_pose]
          properties:
            linf:
              type: [number, 'null']
              description: >-
                τ, the optimal L∞ translation residual of IDQ's L∞ step (session length unit);
                null for methods that have none.
            per_pose:
              type: array
              items: {$ref: '#/components/schemas/PoseResidual'}
            per_motion:
              type: array
              description: >-
                Only with `?include=motions` (`handeye solve --include motions`); formed again on
                request from the solve's pairs (see the `include` parameter).
              items: {$ref: '#/components/schemas/MotionResidual'}
    PoseResidual:
      type: object
      required: [index, id, rotation_deg, translation, outlier]
      properties:
        index:
          type: integer
          minimum: 0
          description: The pair's index (0-based arrival order).
        id:
          type: [string, 'null']
          description: The client's id for the pair, if it had one.
        rotation_deg: {type: number}
        translation:
          type: number
          description: In the calibration's length unit.
        outlier:
          type: boolean
          description: Flagged as an outlier; a candidate to exclude.
    MotionResidual:
      type: object
      required: [i, j, rotation_deg, translation]
      properties:
        i: {type: integer, minimum: 0}
        j: {type: integer, minimum: 0}
        rotation_deg: {type: number}
        translation:
          type: number
          description: In the calibration's length unit.
    Diagnostics:
      type: object
      required: [conditioning, max_axis_angle_deg, translation_rank_sv, warnings]
      properties:
        conditioning:
          type: number
          description: σ3/σ1 of the stacked motion matrix (about sin(φ/2) for two motions whose axes are φ apart).
        max_axis_angle_deg:
          type: number
          description: Largest angle between the rotation axes of two usable motions.
        translation_rank_sv:
          type: number
          description: Smallest singular value of the stacked `(R_A - I)`; near 0 means translation is undetermined.
        usable_motion_count:
          type: integer
          minimum: 0
        warm_start:
          type: boolean
          description: >-
            The refinement began at the session's previous solve under the same settings (its X, Y
            and noise model) rather than at the closed form, because that fit the current pairs
            better. Only a start: the document describes the pairs it was solved on, and a cold
            solve reaches the same X within the refinement's tolerances. False when no refinement
            ran, none was kept (the first solve, a restart, other settings) or the closed form
            fitted better (a camera moved since).
        repaired_poses: {$ref: '#/components/schemas/PoseRepairs'}
        warnings:
          type: array
          items: {type: string}
    Estimate:
      type: object
      required: [X, residuals]
      properties:
        X: {$ref: '#/components/schemas/Transform'}
        residuals: {$ref: '#/components/schemas/ResidualSummary'}
    Uncertainty:
      type: object
      description: >-
        When refinement ran: standard deviations of X's rotation about each axis and of each
        translation component; `total` is the square root of the trace (the RMS size of the expected
        error). Four-axis data without a constraint: every translation figure with a component
        along the undetermined axis is null (unknown), as is `total`; four-axis data add
        `along_axis` (null without a constraint) and `orthogonal_to_axis`. `radius_95` is the
        radius that holds the error with probability 0.95 (per axis, 95 % is 1.96 σ). The figures
        come from the noise model in `noise_model`, including the uncertainty of its estimated σ's
        and serially correlated stops (README, Methods).
      required: [rotation_deg, translation]
      properties:
        rotation_deg:
          type: object
          required: [x, y, z, total, radius_95]
          properties:
            x: {type: number}
            y: {type: number}
            z: {type: number}
            total: {type: number}
            radius_95: {type: number}
        translation:
          type: object
          required: [x, y, z, total, radius_95, unit]
          properties:
            x: {type: [number, 'null']}
            y: {type: [number, 'null']}
            z: {type: [number, 'null']}
            total: {type: [number, 'null']}
            radius_95: {type: [number, 'null']}
            along_axis: {type: [number, 'null']}
            orthogonal_to_axis: {type: number}
            unit: {$ref: '#/components/schemas/LengthUnit'}
    NoiseSetting:
      description: >-
        The noise model of the refinement (issue 13). `auto` (the default): every σ estimated from
        the data from 6 stops on. An object fixes the components given (σ per axis; degrees, and
        lengths in the session's unit) and estimates the others; all five given: a fixed model,
        tested against the residuals.
      oneOf:
        - type: string
          enum: [auto]
        - type: object
          additionalProperties: false
          properties:
            camera:
              type: object
              additionalProperties: false
              properties:
                rotation_deg: {type: number, exclusiveMinimum: 0}
                translation: {type: number, exclusiveMinimum: 0, description: lateral (camera x, y)}
                translation_depth: {type: number, exclusiveMinimum: 0, description: along the camera's +z}
            robot:
              type: object
              additionalProperties: false
              properties:
                rotation_deg: {type: number, exclusiveMinimum: 0}
                translation: {type: number, exclusiveMinimum: 0}
    NoiseModel:
      type: object
      description: >-
        The σ's the refinement used; `estimated` when some came from the data; the components
        estimated and fixed; `notes` say which combination was estimated where components are not
        separable (robot translation from camera translation) or were tied; `variance_factor` is
        the a-posteriori σ0² (≈ 1 when the model fits) and `uncertainty_scaled` whether the
        uncertainty was multiplied by it (a fixed or default model the residuals reject).
      required: [estimated, camera, robot, estimated_components, fixed_components, notes,
                 variance_factor, uncertainty_scaled, serial_correlation]
      properties:
        estimated: {type: boolean}
        camera:
          type: object
          required: [rotation_deg, translation, translation_depth, unit]
          properties:
            rotation_deg: {type: number}
            translation: {type: number}
            translation_depth: {type: number}
            unit: {$ref: '#/components/schemas/LengthUnit'}
        robot:
          type: object
          required: [rotation_deg, translation, unit]
          properties:
            rotation_deg: {type: number}
            translation: {type: number}
            unit: {$ref: '#/components/schemas/LengthUnit'}
        estimated_components: {type: array, items: {type: string}}
        fixed_components: {type: array, items: {type: string}}
        notes: {type: array, items: {type: string}}
        variance_factor: {type: number}
        uncertainty_scaled: {type: boolean}
        serial_correlation:
          type: number
          description: Lag-1 correlation of consecutive stops' whitened residuals.
    Calibration:
      type: object
      description: >-
        The calibration document: the same document `handeye solve` prints. Lengths are in the
        session's length unit.
      required:
        - method
        - translation_norm
        - refined
        - configuration
        - pose_count
        - motion_count
        - motions_used
        - X
        - Y
        - residuals
        - diagnostics
        - estimates
        - observability
        - uncertainty
        - noise_model
        - duration_ms
      properties:
        method:
          $ref: '#/components/schemas/Method'
        translation_norm:
          description: IDQ's translation norm; null for the other methods.
          oneOf:
            - $ref: '#/components/schemas/TranslationNorm'
            - type: 'null'
        refined:
          type: boolean
        configuration:
          $ref: '#/components/schemas/Configuration'
        pairing:
          $ref: '#/components/schemas/Pairing'
        pose_count:
          type: integer
          minimum: 0
        motion_count:
          type: integer
          minimum: 0
        motions_used:
          type: integer
          minimum: 0
        X:
          allOf: [{$ref: '#/components/schemas/Transform'}]
          description: '`T_flange_cam` (eye-in-hand) or `T_base_cam` (eye-to-hand).'
        Y:
          allOf: [{$ref: '#/components/schemas/Transform'}]
          description: '`T_base_target` (eye-in-hand) or `T_flange_target` (eye-to-hand).'
        residuals:
          $ref: '#/components/schemas/Residuals'
        diagnostics:
          $ref: '#/components/schemas/Diagnostics'
        estimates:
          type: object
          description: >-
            One entry per stage or method run (e.g. `idq`, `refined`; `four_axis` for the reduced
            closed form of four-axis data), keyed by its name.
          additionalProperties:
            $ref: '#/components/schemas/Estimate'
        time_offset:
          allOf: [{$ref: '#/components/schemas/TimeOffset'}]
          description: Stream sessions only.
        stream:
          allOf: [{$ref: '#/components/schemas/StreamCounts'}]
          description: >-
            Stream sessions only. Their per-pose residual rows are the camera samples used: the
            index is the sample's position in time order, the id `t=<its time>`.
        observability:
          $ref: '#/components/schemas/Observability'
        frames:
          $ref: '#/components/schemas/Frames'
        uncertainty:
          description: Present as an object when refinement ran, else null.
          oneOf:
            - $ref: '#/components/schemas/Uncertainty'
            - type: 'null'
        noise_model:
          description: Present as an object when refinement ran, else null.
          oneOf:
            - $ref: '#/components/schemas/NoiseModel'
            - type: 'null'
        duration_ms:
          type: number
          minimum: 0
        solve_number:
          type: integer
          minimum: 1
          description: In the answer of `POST /v1/sessions/{id}/solve`, the solve's number in the history.
        stale:
          type: boolean
          description: >-
            In the answer of `POST /v1/sessions/{id}/solve`: the pairs changed while it ran, so it is
            not the latest calibration (the session is solved again).

    # ---------------------------------------------------------------- operations
    Health:
      type: object
      required: [status]
      properties:
        status:
          type: string
          examples: [ok]
