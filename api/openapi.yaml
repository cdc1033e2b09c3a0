openapi: 3.1.0
info:
  title: hpr
  description: 'Six-degree-of-freedom flight simulation of high-power rockets: single flights and Monte Carlo sweeps, streamed as NDJSON. Every error response has the body `ErrorBody`.'
  license:
    name: MIT OR Apache-2.0
    identifier: MIT OR Apache-2.0
  version: 0.1.0
paths:
  /aerodynamics:
    post:
      tags:
      - aerodynamics
      summary: |-
        The rocket's aerodynamic coefficients against Mach and angle of attack, as `hpr aero`
        prints them.
      operationId: post_aerodynamics
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/AeroRequest'
        required: true
      responses:
        '200':
          description: 'NDJSON: one `stability` line, a `warning` line for each design warning, then a `coefficients` line for each Mach number and angle (Mach outer, angle inner), at ISA sea level. The same bytes as `hpr aero`.'
          content:
            application/x-ndjson:
              schema:
                $ref: '#/components/schemas/AeroLine'
        '400':
          description: Malformed JSON
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
        '408':
          description: The body did not arrive in time
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
        '413':
          description: Body too large
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
        '415':
          description: The body is not declared as JSON
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
        '422':
          description: A value is wrong; `path` names it
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
        '503':
          description: Every flight slot is taken (see Retry-After), or shutting down
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
  /examples:
    get:
      tags:
      - examples
      summary: Lists the embedded examples.
      operationId: get_examples
      responses:
        '200':
          content:
            application/json:
              schema:
                type: array
                items:
                  $ref: '#/components/schemas/ExampleInfo'
  /examples/{name}:
    get:
      tags:
      - examples
      summary: An embedded example's flight, as `hpr example NAME` prints it.
      operationId: get_example
      parameters:
      - name: name
        in: path
        description: The example's name
        required: true
        schema:
          type: string
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Flight'
        '404':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
  /flights:
    post:
      tags:
      - flights
      summary: Flies one flight and streams its events, rows and summary.
      operationId: post_flight
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/FlightRequest'
        required: true
      responses:
        '200':
          description: 'NDJSON: `event` and `row` lines as the flight reaches them, then one `summary` line (or an `error` line). The same bytes as `hpr fly --rows-every R` for the same flight.'
          content:
            application/x-ndjson:
              schema:
                $ref: '#/components/schemas/FlightStreamLine'
        '400':
          description: Malformed JSON
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
        '408':
          description: The body did not arrive in time
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
        '413':
          description: Body too large
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
        '415':
          description: The body is not declared as JSON
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
        '422':
          description: A value is wrong; `path` names it
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
        '503':
          description: Every flight slot is taken (see Retry-After), or shutting down
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
  /healthz:
    get:
      tags:
      - health
      summary: The process is up.
      operationId: healthz
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Health'
  /metrics:
    get:
      tags:
      - health
      summary: Counters in the Prometheus text format.
      operationId: get_metrics
      responses:
        '200':
          content:
            text/plain; version=0.0.4:
              schema:
                type: string
  /readyz:
    get:
      tags:
      - health
      summary: |-
        The server takes new work: 503 once it is shutting down, or while its workers are wedged
        (jobs waiting and none finished for `HPR_WEDGED_S`).
      operationId: readyz
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Health'
        '503':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
  /sweeps:
    post:
      tags:
      - sweeps
      summary: Flies a Monte Carlo sweep and streams one line per run, progress, and the aggregate.
      operationId: post_sweep
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/SweepRequest'
        required: true
      responses:
        '200':
          description: 'NDJSON: one `run` line per run in index order, a `progress` line every `output.progress_every` runs, then one `aggregate` line (or an `error` line). The same bytes for any number of worker threads.'
          content:
            application/x-ndjson:
              schema:
                $ref: '#/components/schemas/SweepStreamLine'
        '400':
          description: Malformed JSON
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
        '408':
          description: The body did not arrive in time
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
        '413':
          description: Body too large
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
        '415':
          description: The body is not declared as JSON
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
        '422':
          description: A value is wrong (`invalid_value`), or the sweep is over the server's budget (`over_budget`); `path` names it
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
        '503':
          description: Every sweep slot is taken (see Retry-After), or shutting down
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
components:
  schemas:
    AeroLine:
      oneOf:
      - allOf:
        - $ref: '#/components/schemas/StabilityLine'
          description: The stability report.
        - type: object
          required:
          - type
          properties:
            type:
              type: string
              enum:
              - stability
        description: The stability report.
      - allOf:
        - $ref: '#/components/schemas/WarningLine'
          description: A design warning.
        - type: object
          required:
          - type
          properties:
            type:
              type: string
              enum:
              - warning
        description: A design warning.
      - allOf:
        - $ref: '#/components/schemas/CoefficientsLine'
          description: The coefficients at one Mach number and angle.
        - type: object
          required:
          - type
          properties:
            type:
              type: string
              enum:
              - coefficients
        description: The coefficients at one Mach number and angle.
      description: One line of the table's stream, told by its `type`.
    AeroRequest:
      type: object
      description: The body of `POST /aerodynamics`.
      properties:
        alpha_deg:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: Angles of attack, degrees, each in [0, 90] (default 0 and 2).
        example:
          type:
          - string
          - 'null'
          description: The name of an embedded example (see `GET /examples`).
        flight:
          oneOf:
          - $ref: '#/components/schemas/Flight'
            description: The flight whose rocket is tabulated (give this or `example`).
          - type: 'null'
        mach:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: Mach numbers, each in [0, 5) (default OpenRocket's 0.05 … 3).
        overrides:
          type: object
          description: Values to set in the flight, by JSON Pointer (RFC 6901).
      additionalProperties: false
    AeroSpec:
      type: object
      description: |-
        The aerodynamics. With nothing given, drag, normal force and roll are all computed from the
        components (docs/aerodynamics.md); a declared drag table or normal-force table replaces the
        computed one.
      properties:
        body_lift:
          type: boolean
          description: |-
            Body lift (tubes, noses and transitions, growing with sin²α) in the computed normal
            force (default true); RocketPy has none.
        drag_factor:
          type: number
          format: double
          description: |-
            A multiplier on the drag, declared or computed (default 1): a sweep disperses a real
            curve by dispersing this one factor.
        normal_force:
          $ref: '#/components/schemas/NormalForceSpec'
          description: The normal-force model (default `computed`).
        normal_force_factor:
          type: number
          format: double
          description: A multiplier on the normal force, computed or declared (default 1).
        perfect_finish:
          type: boolean
          description: |-
            A perfectly finished rocket: a laminar boundary layer below Re 5·10⁵ and roughness only
            above Re 10⁶ (OpenRocket's "perfect finish"; default false, fully turbulent).
        power_off_drag:
          oneOf:
          - $ref: '#/components/schemas/CdSpec'
            description: |-
              Declared drag while no motor burns (RocketPy's `power_off_drag`, or a table from
              RASAero II or OpenRocket); absent: the computed drag.
          - type: 'null'
        power_on_drag:
          oneOf:
          - $ref: '#/components/schemas/CdSpec'
            description: 'Declared drag while a motor burns (default: the power-off drag); needs `power_off_drag`.'
          - type: 'null'
      additionalProperties: false
    AggregateLine:
      type: object
      description: The last line of a sweep.
      required:
      - type
      - runs
      - succeeded
      - failed
      - terminations
      - apogee_agl_m
      - landing
      properties:
        apogee_agl_m:
          $ref: '#/components/schemas/Stats'
          description: Apogee above the pad, m.
        failed:
          $ref: '#/components/schemas/Failed'
          description: Runs that failed.
        landing:
          $ref: '#/components/schemas/Landing'
          description: Landing points.
        limits:
          oneOf:
          - $ref: '#/components/schemas/LimitsAggregate'
            description: The runs against the site's limits, when the request gives them.
          - type: 'null'
        runs:
          type: integer
          format: int64
          description: Runs.
          minimum: 0
        succeeded:
          type: integer
          format: int64
          description: Runs with a summary.
          minimum: 0
        terminations:
          type: object
          description: Successful runs by termination.
        tolerance:
          type:
          - number
          - 'null'
          format: double
          description: |-
            The runs' integration tolerance (rtol = atol; `SWEEP_TOLERANCE`, 1e-6, unless the
            flight's settings give one); absent for RK4.
        type:
          type: string
          description: Always `aggregate`.
    AirBrakesSpec:
      type: object
      description: An air brake.
      required:
      - levels
      - mach
      - cd
      - mode
      - schedule
      - controller_rate_hz
      properties:
        cd:
          type: array
          items:
            type: array
            items:
              type: number
              format: double
          description: |-
            C_D at each level (rows) and Mach number (columns), on `reference_area_m2`; bilinear
            between them, held beyond the edges.
        clamp:
          type: boolean
          description: Clamp the sampled levels to [0, 1] (default); without it a level outside is an error.
        controller_rate_hz:
          type: number
          format: double
          description: |-
            The controller's rate, Hz: it samples the schedule at t = 0, 1/rate, 2/rate, … and holds
            each level until the next sample.
        levels:
          type: array
          items:
            type: number
            format: double
          description: Deployment levels of the table's rows (0 retracted, 1 fully out), increasing.
        mach:
          type: array
          items:
            type: number
            format: double
          description: Mach numbers of the table's columns, increasing.
        mode:
          $ref: '#/components/schemas/BrakeModeSpec'
          description: |-
            `replace`: while deployed, the brake's C_D·A stands for the whole rocket's drag (its table
            is the rocket's drag with the brakes out); `add`: it adds to the rocket's.
        name:
          type: string
          description: Name.
        reference_area_m2:
          type:
          - number
          - 'null'
          format: double
          description: 'The area the coefficients refer to, m² (default: the rocket''s reference area).'
        schedule:
          type: array
          items:
            type: array
            items:
              type: number
              format: double
          description: 'The schedule: [time s, level] points, interpolated linearly, held beyond the ends.'
      additionalProperties: false
    AtmosphereSpec:
      oneOf:
      - type: string
        description: US Standard Atmosphere 1976.
        enum:
        - isa
      - type: object
        description: A table against height above sea level.
        required:
        - table
        properties:
          table:
            type: object
            description: A table against height above sea level.
            required:
            - height_m
            - pressure_pa
            - temperature_k
            properties:
              height_m:
                type: array
                items:
                  type: number
                  format: double
                description: Heights, m.
              pressure_pa:
                type: array
                items:
                  type: number
                  format: double
                description: Pressures, Pa.
              temperature_k:
                type: array
                items:
                  type: number
                  format: double
                description: Temperatures, K.
      description: The atmosphere.
    BodyTubeSpec:
      type: object
      description: A body tube.
      required:
      - kind
      - station_m
      - length_m
      - radius_m
      properties:
        cd_override:
          type:
          - number
          - 'null'
          format: double
          description: A drag coefficient on the reference area replacing this part's computed drag.
        finish:
          $ref: '#/components/schemas/FinishSpec'
          description: Surface finish (default regular paint, 60 µm).
        kind:
          type: string
          enum:
          - body_tube
        length_m:
          type: number
          format: double
          description: Length, m.
        mass:
          $ref: '#/components/schemas/PartMassSpec'
          description: Mass.
        radius_m:
          type: number
          format: double
          description: Outer radius, m.
        station_m:
          type: number
          format: double
          description: Station of the forward end, m.
      additionalProperties: false
    BrakeModeSpec:
      type: string
      description: Replace or add.
      enum:
      - replace
      - add
    CdSpec:
      oneOf:
      - type: number
        format: double
        description: One value.
      - type: array
        items:
          type: array
          items:
            type: number
            format: double
        description: '[[Mach, C_D], …].'
      description: 'A drag coefficient: a constant, or a table of [Mach, C_D] pairs (linear, constant beyond).'
    CeilingSpec:
      type: object
      description: 'The ceiling: the apogee may not go above it.'
      required:
      - altitude_m
      - datum
      properties:
        altitude_m:
          type: number
          format: double
          description: 'The altitude, m (SI on the wire: 3,048 m is 10,000 ft).'
        datum:
          $ref: '#/components/schemas/Datum'
          description: What it is measured from.
      additionalProperties: false
    CoefficientsLine:
      type: object
      description: |-
        The coefficients at one Mach number and angle of attack, on the reference area and length,
        at ISA sea level (docs/aerodynamics.md, Reports).
      required:
      - mach
      - alpha_deg
      - cn_alpha_per_rad
      - cn
      - cd_total
      - ca
      - c_l0
      - c_lp
      - c_mq
      - cg_station_m
      properties:
        alpha_deg:
          type: number
          format: double
          description: Angle of attack, degrees.
        c_l0:
          type: number
          format: double
          description: Roll forcing from the cant.
        c_lp:
          type: number
          format: double
          description: Roll damping per unit p d/2V.
        c_mq:
          type: number
          format: double
          description: Pitch damping per unit q d/2V about `cg_station_m`, from the components' local flows.
        ca:
          type: number
          format: double
          description: Axial-force coefficient at α.
        cd_base:
          type:
          - number
          - 'null'
          format: double
          description: Its base drag (computed drag).
        cd_friction:
          type:
          - number
          - 'null'
          format: double
          description: Its skin friction (computed drag; null for a declared one).
        cd_pressure:
          type:
          - number
          - 'null'
          format: double
          description: Its pressure drag (computed drag).
        cd_total:
          type: number
          format: double
          description: Drag coefficient at α = 0.
        cg_station_m:
          type: number
          format: double
          description: The centre of mass the moments are about (liftoff), m aft of the nose tip.
        cn:
          type: number
          format: double
          description: Normal-force coefficient at α.
        cn_alpha_per_rad:
          type: number
          format: double
          description: 'Normal-force slope per radian: the small-angle sum at α = 0, C_N/α above.'
        cp_station_m:
          type:
          - number
          - 'null'
          format: double
          description: Centre of pressure, m aft of the nose tip (null without a normal force).
        mach:
          type: number
          format: double
          description: Mach number.
        reynolds:
          type:
          - number
          - 'null'
          format: double
          description: Reynolds number on the rocket's length (computed drag), or null.
    ComponentSpec:
      oneOf:
      - $ref: '#/components/schemas/NoseConeSpec'
      - $ref: '#/components/schemas/BodyTubeSpec'
      - $ref: '#/components/schemas/TransitionSpec'
      - $ref: '#/components/schemas/FinSetSpec'
      - $ref: '#/components/schemas/EllipticalFinSetSpec'
      - $ref: '#/components/schemas/FreeFormFinSetSpec'
      - $ref: '#/components/schemas/TubeFinSetSpec'
      - $ref: '#/components/schemas/RailButtonSpec'
      - $ref: '#/components/schemas/LaunchLugSpec'
      - $ref: '#/components/schemas/PointMassSpec'
      description: One airframe component, `kind`-tagged; `station_m` is its forward end, m aft of the nose tip.
      discriminator:
        propertyName: kind
        mapping:
          body_tube: '#/components/schemas/BodyTubeSpec'
          elliptical_fin_set: '#/components/schemas/EllipticalFinSetSpec'
          fin_set: '#/components/schemas/FinSetSpec'
          free_form_fin_set: '#/components/schemas/FreeFormFinSetSpec'
          launch_lug: '#/components/schemas/LaunchLugSpec'
          nose_cone: '#/components/schemas/NoseConeSpec'
          point_mass: '#/components/schemas/PointMassSpec'
          rail_button: '#/components/schemas/RailButtonSpec'
          transition: '#/components/schemas/TransitionSpec'
          tube_fin_set: '#/components/schemas/TubeFinSetSpec'
    CrossSectionSpec:
      type: string
      description: A fin's cross-section.
      enum:
      - square
      - rounded
      - airfoil
    Datum:
      type: string
      description: Where a ceiling's altitude is measured from.
      enum:
      - agl
      - msl
      - wgs84
    Ellipse:
      type: object
      description: One k-sigma landing ellipse.
      required:
      - sigma
      - probability
      - semi_major_m
      - semi_minor_m
      - major_axis_bearing_deg
      - east_north_m
      - lat_lon_deg
      - lon_lat_deg
      properties:
        east_north_m:
          type: array
          items:
            type: array
            items:
              type: number
              format: double
          description: The ellipse as a closed polygon of [east, north] points from the pad, m.
        lat_lon_deg:
          type: array
          items:
            type: array
            items:
              type: number
              format: double
          description: The same polygon as [latitude, longitude], degrees (heights ignored).
        lon_lat_deg:
          type: array
          items:
            type: array
            items:
              type: number
              format: double
          description: The same polygon as [longitude, latitude], degrees, the order of GeoJSON and KML.
        major_axis_bearing_deg:
          type: number
          format: double
          description: Bearing of the major axis, degrees clockwise from north, in [0, 180).
        probability:
          type: number
          format: double
          description: 'The probability a 2-D normal landing falls inside: 1 − exp(−k²/2).'
        semi_major_m:
          type: number
          format: double
          description: Semi-major axis, m.
        semi_minor_m:
          type: number
          format: double
          description: Semi-minor axis, m.
        sigma:
          type: integer
          format: int32
          description: k.
          minimum: 0
    EllipticalFinSetSpec:
      type: object
      description: 'A set of elliptical fins: half an ellipse on the root chord.'
      required:
      - kind
      - station_m
      - count
      - root_chord_m
      - span_m
      - body_radius_m
      properties:
        body_radius_m:
          type: number
          format: double
          description: Body radius at the root, m.
        cant_deg:
          type: number
          format: double
          description: Cant, degrees.
        cd_override:
          type:
          - number
          - 'null'
          format: double
          description: A drag coefficient on the reference area replacing this set's computed drag.
        count:
          type: integer
          format: int32
          description: Number of fins, 1 to 64.
          maximum: 64
          minimum: 1
        cross_section:
          $ref: '#/components/schemas/CrossSectionSpec'
          description: Cross-section of the edges (default square).
        finish:
          $ref: '#/components/schemas/FinishSpec'
          description: Surface finish (default regular paint, 60 µm).
        kind:
          type: string
          enum:
          - elliptical_fin_set
        mass:
          $ref: '#/components/schemas/PartMassSpec'
          description: Mass of the whole set.
        roll_deg:
          type: number
          format: double
          description: Roll position of the first fin, degrees from x_B toward y_B (default 0).
        root_chord_m:
          type: number
          format: double
          description: Root chord, m.
        section_lift_slope_per_rad:
          type:
          - number
          - 'null'
          format: double
          description: Section lift slope, per radian (default 2π, a flat plate).
        span_m:
          type: number
          format: double
          description: Span, m.
        station_m:
          type: number
          format: double
          description: Station of the root chord's leading edge, m.
        thickness_m:
          type: number
          format: double
          description: Thickness, m.
      additionalProperties: false
    EnvironmentSpec:
      type: object
      description: The environment.
      required:
      - latitude_deg
      - longitude_deg
      properties:
        atmosphere:
          $ref: '#/components/schemas/AtmosphereSpec'
          description: The atmosphere.
        earth_rotation:
          type: boolean
          description: |-
            Whether the Earth turns under the flight (Coriolis force), default true. With a constant
            gravity, true keeps the WGS84 ellipsoid and its rotation with gravity of that magnitude
            along the normal; false gives a flat, non-rotating Earth.
        elevation_m:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Site elevation above sea level, m (ellipsoidal height minus the geoid undulation). Give
            this or `ellipsoidal_height_m`.
        ellipsoidal_height_m:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Site height above the WGS84 ellipsoid, m (what a GNSS receiver reports). Give this or
            `elevation_m`.
        geoid_undulation_m:
          type: number
          format: double
          description: 'Geoid undulation N, m: the height of sea level above the ellipsoid at the site.'
        gravity:
          $ref: '#/components/schemas/GravitySpec'
          description: 'Gravity: `normal` (WGS84 Somigliana, default) or a constant in m/s².'
        latitude_deg:
          type: number
          format: double
          description: Geodetic latitude, degrees.
        longitude_deg:
          type: number
          format: double
          description: Longitude, degrees east.
        wind:
          $ref: '#/components/schemas/WindSpec'
          description: The wind.
      additionalProperties: false
    ErrorBody:
      type: object
      description: The body of every error response.
      required:
      - error
      properties:
        error:
          $ref: '#/components/schemas/ErrorDetail'
          description: The error.
    ErrorCode:
      type: string
      description: What kind of error.
      enum:
      - malformed_json
      - invalid_value
      - payload_too_large
      - not_found
      - method_not_allowed
      - busy
      - shutting_down
      - unsupported_media_type
      - request_timeout
      - over_budget
      - unauthorized
      - rate_limited
      - quota_exceeded
      - internal
    ErrorDetail:
      type: object
      description: The error's details.
      required:
      - code
      - reason
      properties:
        code:
          $ref: '#/components/schemas/ErrorCode'
          description: What kind of error.
        path:
          type:
          - string
          - 'null'
          description: The JSON path of the field at fault (`flight.rocket.components[2].span_m`), when one is.
        reason:
          type: string
          description: Why, in words.
    ErrorLineSchema:
      type: object
      description: The line that ends a stream that failed after its 200.
      required:
      - message
      properties:
        message:
          type: string
          description: What failed.
    EventDetail:
      oneOf:
      - type: object
        description: A burnout's motor.
        required:
        - motor
        properties:
          motor:
            type: integer
            description: Index in `motors`.
            minimum: 0
      - type: object
        description: A parachute's trigger or opening.
        required:
        - parachute
        properties:
          parachute:
            type: integer
            description: Index in `parachutes`.
            minimum: 0
      - type: object
        description: A user event's name.
        required:
        - name
        properties:
          name:
            type: string
            description: Its name.
      description: Which motor, parachute or user event an event is about.
    EventHead:
      type: object
      description: An event's name and detail (the line carries the sample's [`Row`] fields after them).
      required:
      - event
      properties:
        detail:
          oneOf:
          - $ref: '#/components/schemas/EventDetail'
            description: The motor, parachute or name, for the events that have one.
          - type: 'null'
        event:
          $ref: '#/components/schemas/EventName'
          description: What happened.
    EventName:
      type: string
      description: What happened at an event.
      enum:
      - liftoff
      - rail_exit
      - stall
      - burnout
      - apogee
      - parachute_trigger
      - parachute_open
      - user
      - ground_hit
    EventSchema:
      allOf:
      - $ref: '#/components/schemas/EventHead'
        description: The event.
      - $ref: '#/components/schemas/Row'
        description: The sample.
      description: 'An event line: what happened, then the sample at its time (a row''s fields).'
    ExampleInfo:
      type: object
      description: An embedded example's name and description.
      required:
      - name
      - about
      properties:
        about:
          type: string
          description: One line about it.
        name:
          type: string
          description: 'Name, for `GET /examples/{name}` and `{"example": name}`.'
    Failed:
      type: object
      description: Failed runs.
      required:
      - total
      - by_cause
      properties:
        by_cause:
          type: object
          description: By cause.
        total:
          type: integer
          format: int64
          description: All failed runs.
          minimum: 0
    FinSetSpec:
      type: object
      description: A set of trapezoidal fins.
      required:
      - kind
      - station_m
      - count
      - root_chord_m
      - tip_chord_m
      - span_m
      - body_radius_m
      properties:
        body_radius_m:
          type: number
          format: double
          description: Body radius at the root, m.
        cant_deg:
          type: number
          format: double
          description: Cant, degrees.
        cd_override:
          type:
          - number
          - 'null'
          format: double
          description: A drag coefficient on the reference area replacing this set's computed drag.
        count:
          type: integer
          format: int32
          description: Number of fins, 1 to 64.
          maximum: 64
          minimum: 1
        cross_section:
          $ref: '#/components/schemas/CrossSectionSpec'
          description: Cross-section of the edges (default square).
        finish:
          $ref: '#/components/schemas/FinishSpec'
          description: Surface finish (default regular paint, 60 µm).
        kind:
          type: string
          enum:
          - fin_set
        mass:
          $ref: '#/components/schemas/PartMassSpec'
          description: Mass of the whole set.
        roll_deg:
          type: number
          format: double
          description: Roll position of the first fin, degrees from x_B toward y_B (default 0).
        root_chord_m:
          type: number
          format: double
          description: Root chord, m.
        section_lift_slope_per_rad:
          type:
          - number
          - 'null'
          format: double
          description: Section lift slope, per radian (default 2π, a flat plate).
        span_m:
          type: number
          format: double
          description: Span, m.
        station_m:
          type: number
          format: double
          description: Station of the root chord's leading edge, m.
        sweep_m:
          type: number
          format: double
          description: Leading-edge sweep length, m.
        thickness_m:
          type: number
          format: double
          description: Thickness, m.
        tip_chord_m:
          type: number
          format: double
          description: Tip chord, m.
      additionalProperties: false
    FinishName:
      type: string
      description: OpenRocket's named finishes and their roughness heights.
      enum:
      - rough
      - rough_unfinished
      - unfinished
      - normal
      - smooth
      - optimum
      - polished
      - finish_polished
      - mirror
    FinishSpec:
      oneOf:
      - $ref: '#/components/schemas/FinishName'
        description: A named finish.
      - type: object
        description: An equivalent sand-grain roughness height.
        required:
        - roughness_m
        properties:
          roughness_m:
            type: number
            format: double
            description: m.
      description: |-
        A surface finish: one of OpenRocket's named finishes (its roughness heights, after Hoerner
        1965) or a roughness height.
    Flight:
      type: object
      description: A whole flight.
      required:
      - rocket
      - motors
      - environment
      - launch
      properties:
        air_brakes:
          type: array
          items:
            $ref: '#/components/schemas/AirBrakesSpec'
          description: Air brakes, deployed on a schedule.
        environment:
          $ref: '#/components/schemas/EnvironmentSpec'
          description: Site, gravity, air, wind.
        launch:
          $ref: '#/components/schemas/LaunchSpec'
          description: The rail.
        motors:
          type: array
          items:
            $ref: '#/components/schemas/MotorSpec'
          description: The motors.
        parachutes:
          type: array
          items:
            $ref: '#/components/schemas/ParachuteSpec'
          description: Recovery.
        rocket:
          $ref: '#/components/schemas/RocketSpec'
          description: The airframe and its aerodynamics.
        settings:
          $ref: '#/components/schemas/SettingsSpec'
          description: Integration settings and limits.
      additionalProperties: false
    FlightOutput:
      type: object
      description: What a flight's stream carries.
      properties:
        fields:
          type:
          - array
          - 'null'
          items:
            type: string
          description: |-
            Which fields a row line keeps (all when absent; `type` always). Event lines and the
            summary keep all theirs.
        format:
          $ref: '#/components/schemas/Format'
          description: How the flight is written (default `ndjson`).
        rows_every_s:
          type: number
          format: double
          description: Seconds between rows; 0 for none. Default 0.1, as `hpr fly`.
        units:
          $ref: '#/components/schemas/Units'
          description: Units of the `svg` plots (`si` or `imperial`); numbers on the wire stay SI.
      additionalProperties: false
    FlightRequest:
      type: object
      description: 'Body of `POST /flights`: a whole flight, or an embedded example with overrides.'
      properties:
        example:
          type:
          - string
          - 'null'
          description: The name of an embedded example (see `GET /examples`).
        flight:
          oneOf:
          - $ref: '#/components/schemas/Flight'
            description: The flight (give this or `example`).
          - type: 'null'
        limits:
          oneOf:
          - $ref: '#/components/schemas/LimitsSpec'
            description: |-
              The site's limits (a waiver, a ceiling, keep-out areas): the summary says whether the
              flight stayed inside them.
          - type: 'null'
        output:
          $ref: '#/components/schemas/FlightOutput'
          description: What the stream carries.
        overrides:
          type: object
          description: |-
            Values to set in the flight, by JSON Pointer (RFC 6901), e.g.
            `{"/launch/inclination_deg": 85}`.
      additionalProperties: false
    FlightStreamLine:
      oneOf:
      - allOf:
        - $ref: '#/components/schemas/EventSchema'
          description: An event.
        - type: object
          required:
          - type
          properties:
            type:
              type: string
              enum:
              - event
        description: An event.
      - allOf:
        - $ref: '#/components/schemas/Row'
          description: A row.
        - type: object
          required:
          - type
          properties:
            type:
              type: string
              enum:
              - row
        description: A row.
      - allOf:
        - $ref: '#/components/schemas/Summary'
          description: The last line of a flight that ran.
        - type: object
          required:
          - type
          properties:
            type:
              type: string
              enum:
              - summary
        description: The last line of a flight that ran.
      - allOf:
        - $ref: '#/components/schemas/ErrorLineSchema'
          description: The last line of a stream that failed.
        - type: object
          required:
          - type
          properties:
            type:
              type: string
              enum:
              - error
        description: The last line of a stream that failed.
      - allOf:
        - $ref: '#/components/schemas/WarningLine'
          description: 'A design warning: before the first line, or after the `rail_exit` event it is about.'
        - type: object
          required:
          - type
          properties:
            type:
              type: string
              enum:
              - warning
        description: 'A design warning: before the first line, or after the `rail_exit` event it is about.'
      description: One line of a flight's stream, told by its `type`.
    Format:
      type: string
      description: How a flight or a sweep is written.
      enum:
      - ndjson
      - csv
      - geojson
      - kml
      - svg
    Fraction:
      type: object
      description: A fraction of runs, with its 95 % Wilson interval.
      required:
      - count
      - of
      properties:
        count:
          type: integer
          format: int64
          description: Runs counted.
          minimum: 0
        fraction:
          type:
          - number
          - 'null'
          format: double
          description: count / of.
        of:
          type: integer
          format: int64
          description: Out of these (the runs that landed, or that reached an apogee for the ceiling).
          minimum: 0
        wilson_95:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: The 95 % Wilson score interval of the fraction, [low, high].
    FreeFormFinSetSpec:
      type: object
      description: |-
        A set of free-form fins: one fin's outline as points (x aft of the root's leading edge,
        y out from the root), from [0, 0] round to the root's trailing edge [c_r, 0].
      required:
      - kind
      - station_m
      - count
      - points_m
      - body_radius_m
      properties:
        body_radius_m:
          type: number
          format: double
          description: Body radius at the root, m.
        cant_deg:
          type: number
          format: double
          description: Cant, degrees.
        cd_override:
          type:
          - number
          - 'null'
          format: double
          description: A drag coefficient on the reference area replacing this set's computed drag.
        count:
          type: integer
          format: int32
          description: Number of fins, 1 to 64.
          maximum: 64
          minimum: 1
        cross_section:
          $ref: '#/components/schemas/CrossSectionSpec'
          description: Cross-section of the edges (default square).
        finish:
          $ref: '#/components/schemas/FinishSpec'
          description: Surface finish (default regular paint, 60 µm).
        kind:
          type: string
          enum:
          - free_form_fin_set
        mass:
          $ref: '#/components/schemas/PartMassSpec'
          description: Mass of the whole set.
        points_m:
          type: array
          items:
            type: array
            items:
              type: number
              format: double
          description: The outline's points [x, y], m.
        roll_deg:
          type: number
          format: double
          description: Roll position of the first fin, degrees from x_B toward y_B (default 0).
        section_lift_slope_per_rad:
          type:
          - number
          - 'null'
          format: double
          description: Section lift slope, per radian (default 2π, a flat plate).
        station_m:
          type: number
          format: double
          description: Station of the root chord's leading edge, m.
        thickness_m:
          type: number
          format: double
          description: Thickness, m.
      additionalProperties: false
    Geometry:
      oneOf:
      - type: object
        description: One polygon.
        required:
        - coordinates
        - type
        properties:
          coordinates:
            type: array
            items:
              type: array
              items:
                type: array
                items:
                  type: number
                  format: double
            description: Its rings.
          type:
            type: string
            enum:
            - Polygon
      - type: object
        description: Several.
        required:
        - coordinates
        - type
        properties:
          coordinates:
            type: array
            items:
              type: array
              items:
                type: array
                items:
                  type: array
                  items:
                    type: number
                    format: double
            description: Each polygon's rings.
          type:
            type: string
            enum:
            - MultiPolygon
      description: |-
        A GeoJSON polygon geometry (RFC 7946 §3.1.6–3.1.7): rings of [longitude, latitude]
        positions (a third number, a height, is allowed and ignored), the first the outer boundary
        and the others holes.
    GrainsSpec:
      type: object
      description: Grain data (RocketPy `SolidMotor`).
      required:
      - count
      - density_kg_m3
      - outer_radius_m
      - initial_inner_radius_m
      - initial_height_m
      - separation_m
      - cg_m
      properties:
        cg_m:
          type: number
          format: double
          description: Centre of the grain stack, m forward of the nozzle exit.
        count:
          type: integer
          format: int32
          description: Grain count.
          minimum: 0
        density_kg_m3:
          type: number
          format: double
          description: Density, kg/m³.
        initial_height_m:
          type: number
          format: double
          description: Initial height, m.
        initial_inner_radius_m:
          type: number
          format: double
          description: Initial inner radius, m.
        outer_radius_m:
          type: number
          format: double
          description: Outer radius, m.
        separation_m:
          type: number
          format: double
          description: Separation, m.
      additionalProperties: false
    GravitySpec:
      oneOf:
      - type: string
        description: WGS84 normal gravity.
        enum:
        - normal
      - type: object
        description: Constant, m/s².
        required:
        - constant_m_s2
        properties:
          constant_m_s2:
            type: number
            format: double
            description: Constant, m/s².
      description: Gravity.
    Health:
      type: object
      description: Health and readiness.
      required:
      - status
      properties:
        status:
          type: string
          description: '`ok`, `ready`.'
    IntegratorSpec:
      type: string
      description: Integrators.
      enum:
      - dormand_prince
      - rk4
    KeepOutFraction:
      type: object
      description: The runs inside one keep-out area.
      required:
      - name
      - inside
      properties:
        inside:
          $ref: '#/components/schemas/Fraction'
          description: Runs that landed inside it, of those that landed.
        name:
          type: string
          description: The area's name.
    KeepOutSpec:
      oneOf:
      - type: object
        description: A Feature.
        required:
        - type
        - geometry
        properties:
          geometry:
            $ref: '#/components/schemas/Geometry'
            description: The area.
          properties:
            type:
            - object
            - 'null'
            description: '`name`, optional.'
          type:
            type: string
            description: Always `Feature`.
      - $ref: '#/components/schemas/Geometry'
        description: A geometry.
      description: |-
        A keep-out area: a GeoJSON Feature with a polygon geometry (its `properties.name` names it),
        or a bare polygon geometry.
    KeepOutVerdict:
      type: object
      description: A flight against one keep-out area.
      required:
      - name
      properties:
        inside:
          type:
          - boolean
          - 'null'
          description: Landed inside it.
        name:
          type: string
          description: The area's name.
    Landing:
      type: object
      description: The landing points' statistics.
      required:
      - count
      - east_m
      - north_m
      - ellipses
      properties:
        count:
          type: integer
          format: int64
          description: Runs that landed.
          minimum: 0
        covariance_m2:
          type:
          - array
          - 'null'
          items:
            type: array
            items:
              type: number
              format: double
          description: 'Sample covariance of (east, north), m²: [[ee, en], [en, nn]].'
        east_m:
          $ref: '#/components/schemas/Stats'
          description: East of the pad, m.
        ellipses:
          type: array
          items:
            $ref: '#/components/schemas/Ellipse'
          description: The 1σ, 2σ and 3σ ellipses (none with fewer than two landings).
        north_m:
          $ref: '#/components/schemas/Stats'
          description: North of the pad, m.
        pad_circle_99_m:
          type:
          - number
          - 'null'
          format: double
          description: The radius of the smallest circle around the pad that holds 99 % of the landings, m.
    LaunchLugSpec:
      type: object
      description: |-
        A launch lug: a short tube on the body. Its drag needs its diameters; without them it is
        OpenRocket's default lug (10 mm outside, a 1 mm wall).
      required:
      - kind
      - station_m
      - length_m
      properties:
        cd_override:
          type:
          - number
          - 'null'
          format: double
          description: A drag coefficient on the reference area replacing this part's computed drag.
        finish:
          $ref: '#/components/schemas/FinishSpec'
          description: Surface finish (default regular paint, 60 µm).
        inner_diameter_m:
          type:
          - number
          - 'null'
          format: double
          description: Inner diameter, m (default the outer less 2 mm).
        kind:
          type: string
          enum:
          - launch_lug
        length_m:
          type: number
          format: double
          description: Length, m.
        mass_kg:
          type: number
          format: double
          description: Mass, kg.
        outer_diameter_m:
          type:
          - number
          - 'null'
          format: double
          description: Outer diameter, m (default 0.010).
        station_m:
          type: number
          format: double
          description: Station of its forward end, m.
      additionalProperties: false
    LaunchSpec:
      type: object
      description: The rail.
      required:
      - rail_length_m
      - inclination_deg
      properties:
        friction:
          type: number
          format: double
          description: Coulomb friction coefficient.
        heading_deg:
          type: number
          format: double
          description: Heading, degrees clockwise from north.
        inclination_deg:
          type: number
          format: double
          description: Inclination above the horizon, degrees (90 is vertical).
        rail_length_m:
          type: number
          format: double
          description: Rail length, m.
      additionalProperties: false
    LimitsAggregate:
      type: object
      description: A sweep against the site's limits.
      required:
      - keep_out
      properties:
        above_ceiling:
          oneOf:
          - $ref: '#/components/schemas/Fraction'
            description: Runs whose apogee went above the ceiling.
          - type: 'null'
        ceiling_agl_m:
          type:
          - number
          - 'null'
          format: double
          description: The ceiling as a height above the pad, m.
        keep_out:
          type: array
          items:
            $ref: '#/components/schemas/KeepOutFraction'
          description: Runs that landed inside each keep-out area.
        outside_waiver:
          oneOf:
          - $ref: '#/components/schemas/Fraction'
            description: Runs that landed outside the waiver.
          - type: 'null'
    LimitsSpec:
      type: object
      description: A site's limits, each optional.
      properties:
        ceiling:
          oneOf:
          - $ref: '#/components/schemas/CeilingSpec'
            description: How high it may go.
          - type: 'null'
        keep_out:
          type: array
          items:
            $ref: '#/components/schemas/KeepOutSpec'
          description: Where it must not land.
        waiver:
          oneOf:
          - $ref: '#/components/schemas/WaiverSpec'
            description: Where the rocket may land.
          - type: 'null'
      additionalProperties: false
    MassOverrideSpec:
      type: object
      description: Declared mass properties (RocketPy's `Rocket(mass, inertia, center_of_mass_without_motor)`).
      required:
      - mass_kg
      - cg_station_m
      - inertia_kg_m2
      properties:
        cg_station_m:
          type: number
          format: double
          description: Centre of mass, m aft of the nose tip.
        inertia_kg_m2:
          type: array
          items:
            type: number
            format: double
          description: |-
            Inertia about that centre: [I_11, I_22, I_33] (transverse, transverse, axial) or the six
            [I_11, I_22, I_33, I_12, I_13, I_23], kg·m².
        mass_kg:
          type: number
          format: double
          description: Mass without motors, kg.
      additionalProperties: false
    MotorSpec:
      type: object
      description: A motor at its station.
      required:
      - nozzle_station_m
      - thrust
      properties:
        diameter_m:
          type:
          - number
          - 'null'
          format: double
          description: 'Motor diameter, m (default: the `.eng` file''s).'
        dry_cg_m:
          type:
          - number
          - 'null'
          format: double
          description: 'Centre of dry mass, m forward of the nozzle exit (default: half the motor''s length).'
        dry_inertia_kg_m2:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: |-
            Dry inertia about the centre of dry mass: [transverse, axial], kg·m² (default: a solid
            cylinder of the motor's size).
        dry_mass_kg:
          type:
          - number
          - 'null'
          format: double
          description: 'Dry mass, kg (default: the `.eng` file''s total less propellant).'
        grains:
          oneOf:
          - $ref: '#/components/schemas/GrainsSpec'
            description: |-
              RocketPy `SolidMotor` grains; without them (and without a table) the propellant is a
              lumped cylinder.
          - type: 'null'
        ignition_s:
          type: number
          format: double
          description: Ignition time, s.
        length_m:
          type:
          - number
          - 'null'
          format: double
          description: 'Motor length, m (default: the `.eng` file''s).'
        nozzle_exit_radius_m:
          type: number
          format: double
          description: Nozzle exit radius, m.
        nozzle_station_m:
          type: number
          format: double
          description: Station of the nozzle exit, m aft of the nose tip.
        propellant_cg_m:
          type:
          - number
          - 'null'
          format: double
          description: Propellant centre, m forward of the nozzle exit (lumped propellant; default mid-length).
        propellant_mass_kg:
          type:
          - number
          - 'null'
          format: double
          description: 'Propellant mass, kg (default: the `.eng` file''s).'
        propellant_table:
          oneOf:
          - $ref: '#/components/schemas/PropellantTableSpec'
            description: |-
              The propellant's mass, centre and inertia against time (a hybrid or liquid motor, whose
              propellant does not burn away in proportion to the impulse); instead of
              `propellant_mass_kg`, `propellant_cg_m` and `grains`.
          - type: 'null'
        reference_pressure_pa:
          type:
          - number
          - 'null'
          format: double
          description: The pressure the curve was measured at, Pa (thrust is corrected to ambient pressure).
        thrust:
          $ref: '#/components/schemas/ThrustSpec'
          description: The thrust curve.
        thrust_factor:
          type: number
          format: double
          description: |-
            A multiplier on the thrust at every point of the curve, after `total_impulse_ns`
            (default 1): the impulse scales with it, thrust-scaled as above. A sweep disperses a real
            curve's impulse coherently by dispersing this one factor.
        total_impulse_ns:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Scales the curve's thrust so that its total impulse is this, N·s (default: the curve's
            own). Thrust-scaled: the burn time and the propellant stay, so the effective exhaust
            velocity changes with it.
      additionalProperties: false
    NormalForceSpec:
      oneOf:
      - type: string
        description: |-
          Computed per component: Barrowman with compressibility below Mach 0.9, a transonic
          blend, supersonic strip theory to Mach 5, body lift (docs/aerodynamics.md).
        enum:
        - computed
      - type: string
        description: |-
          RocketPy 1.13.0's conventions: Barrowman's components with Diederich's fin correlation
          and RocketPy's β, no body lift (for comparisons with RocketPy; `barrowman` is an alias).
        enum:
        - rocketpy
      - type: string
        description: 'None: drag only.'
        enum:
        - none
      - type: object
        description: |-
          A declared table of C_N and the centre of pressure against Mach and α (as RASAero II
          exports), replacing the computed normal force.
        required:
        - table
        properties:
          table:
            $ref: '#/components/schemas/NormalForceTableSpec'
            description: |-
              A declared table of C_N and the centre of pressure against Mach and α (as RASAero II
              exports), replacing the computed normal force.
      description: Normal-force models.
    NormalForceTableSpec:
      type: object
      description: |-
        C_N and the centre of pressure on a Mach × α grid, bilinear between the points and held
        beyond the ends.
      required:
      - mach
      - alpha_deg
      - cn
      - cp_station_m
      properties:
        alpha_deg:
          type: array
          items:
            type: number
            format: double
          description: Angles of attack, degrees, increasing from 0.
        cn:
          type: array
          items:
            type: array
            items:
              type: number
              format: double
          description: 'C_N on the reference area: one row per Mach number, one value per angle.'
        cp_station_m:
          type: array
          items:
            type: array
            items:
              type: number
              format: double
          description: 'Centre of pressure, m aft of the nose tip: one row per Mach number, one value per angle.'
        mach:
          type: array
          items:
            type: number
            format: double
          description: Mach numbers, increasing, ≥ 0.
      additionalProperties: false
    NormalSpec:
      type: object
      description: |-
        A normal distribution, truncated to [min, max] when either is given (drawn by inverting
        the truncated CDF, so that no impossible value is ever drawn and no draw is thrown away).
      required:
      - std
      properties:
        max:
          type:
          - number
          - 'null'
          format: double
          description: The largest draw (default none).
        mean:
          type: number
          format: double
          description: Mean (default 0).
        min:
          type:
          - number
          - 'null'
          format: double
          description: The smallest draw (default none).
        std:
          type: number
          format: double
          description: Standard deviation, >= 0.
      additionalProperties: false
    NoseConeSpec:
      type: object
      description: A nose cone, its tip at `station_m`.
      required:
      - kind
      - shape
      - length_m
      - base_radius_m
      properties:
        base_radius_m:
          type: number
          format: double
          description: Base radius, m.
        cd_override:
          type:
          - number
          - 'null'
          format: double
          description: A drag coefficient on the reference area replacing this part's computed drag.
        finish:
          $ref: '#/components/schemas/FinishSpec'
          description: Surface finish (default regular paint, 60 µm).
        kind:
          type: string
          enum:
          - nose_cone
        length_m:
          type: number
          format: double
          description: Length, m.
        mass:
          $ref: '#/components/schemas/PartMassSpec'
          description: Mass.
        shape:
          $ref: '#/components/schemas/NoseShapeSpec'
          description: Profile.
        station_m:
          type: number
          format: double
          description: Station of the tip, m.
      additionalProperties: false
    NoseShapeSpec:
      oneOf:
      - type: string
        description: Straight cone.
        enum:
        - conical
      - type: string
        description: Tangent ogive.
        enum:
        - ogive
      - type: string
        description: Von Kármán (Haack, C = 0).
        enum:
        - von_karman
      - type: string
        description: LV-Haack (C = 1/3).
        enum:
        - lv_haack
      - type: string
        description: Parabolic series with K = 0.5 ("parabolic").
        enum:
        - parabolic
      - type: string
        description: Power series with n = 0.5.
        enum:
        - power_half
      - type: string
        description: Elliptical.
        enum:
        - elliptical
      - type: object
        description: Haack series with parameter C (0 von Kármán, 1/3 LV-Haack).
        required:
        - haack
        properties:
          haack:
            type: object
            description: Haack series with parameter C (0 von Kármán, 1/3 LV-Haack).
            required:
            - c
            properties:
              c:
                type: number
                format: double
                description: C.
      - type: object
        description: Parabolic series with parameter K (0 cone, 0.5 half, 0.75 three-quarter, 1 full).
        required:
        - parabolic_series
        properties:
          parabolic_series:
            type: object
            description: Parabolic series with parameter K (0 cone, 0.5 half, 0.75 three-quarter, 1 full).
            required:
            - k
            properties:
              k:
                type: number
                format: double
                description: K.
      - type: object
        description: Power series r = R (x/L)^n, 0 < n ≤ 1.
        required:
        - power_series
        properties:
          power_series:
            type: object
            description: Power series r = R (x/L)^n, 0 < n ≤ 1.
            required:
            - n
            properties:
              n:
                type: number
                format: double
                description: n.
      - type: object
        description: |-
          OpenRocket's ogive with parameter κ in [0, 1]: 1 the tangent ogive, smaller values
          secant ogives, 0 a cone.
        required:
        - ogive_series
        properties:
          ogive_series:
            type: object
            description: |-
              OpenRocket's ogive with parameter κ in [0, 1]: 1 the tangent ogive, smaller values
              secant ogives, 0 a cone.
            required:
            - k
            properties:
              k:
                type: number
                format: double
                description: κ.
      description: Nose-cone and transition profiles.
    ParachuteSpec:
      type: object
      description: A parachute.
      required:
      - name
      - cd_s_m2
      - trigger
      properties:
        cd_s_m2:
          type: number
          format: double
          description: C_D·S, m².
        lag_s:
          type: number
          format: double
          description: Trigger to open, s.
        name:
          type: string
          description: Name.
        trigger:
          $ref: '#/components/schemas/TriggerSpec'
          description: What opens it.
      additionalProperties: false
    PartMassSpec:
      oneOf:
      - type: object
        description: A weighed mass, optionally with its centre from the part's forward end.
        required:
        - mass_kg
        properties:
          cg_from_fore_m:
            type:
            - number
            - 'null'
            format: double
            description: m aft of the part's forward end.
          mass_kg:
            type: number
            format: double
            description: kg.
      - type: object
        description: A material.
        required:
        - density_kg_m3
        properties:
          density_kg_m3:
            type: number
            format: double
            description: kg/m³.
          wall_thickness_m:
            type:
            - number
            - 'null'
            format: double
            description: m; solid when absent.
      description: How a part's mass is given.
    Perturbation:
      type: object
      description: 'One perturbation: exactly one of `normal`, `uniform`, `triangular`, `choices`, and a scale.'
      properties:
        choices:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: One of these values, each equally likely.
        normal:
          oneOf:
          - $ref: '#/components/schemas/NormalSpec'
            description: Normal draws.
          - type: 'null'
        scale:
          $ref: '#/components/schemas/Scale'
          description: |-
            How the draw changes the value (default `absolute`; with `choices` use `value` to set
            the field to the chosen value).
        triangular:
          oneOf:
          - $ref: '#/components/schemas/TriangularSpec'
            description: Triangular draws.
          - type: 'null'
        uniform:
          oneOf:
          - $ref: '#/components/schemas/UniformSpec'
            description: Uniform draws.
          - type: 'null'
      additionalProperties: false
    Phase:
      type: string
      description: The phase of the flight.
      enum:
      - pad
      - rail
      - free
      - descent
    PointMassSpec:
      type: object
      description: A point mass on the axis.
      required:
      - kind
      - station_m
      - mass_kg
      properties:
        kind:
          type: string
          enum:
          - point_mass
        mass_kg:
          type: number
          format: double
          description: Mass, kg.
        station_m:
          type: number
          format: double
          description: Station, m.
      additionalProperties: false
    ProgressLine:
      type: object
      description: A progress line.
      required:
      - type
      - done
      - total
      - failed
      properties:
        done:
          type: integer
          format: int64
          description: Runs done.
          minimum: 0
        failed:
          type: integer
          format: int64
          description: Runs failed so far.
          minimum: 0
        total:
          type: integer
          format: int64
          description: Runs in the sweep.
          minimum: 0
        type:
          type: string
          description: Always `progress`.
    PropellantTableSpec:
      type: object
      description: |-
        A propellant tabulated against time from ignition: mass (cubic Hermite on the mass flow
        where it is given, linear otherwise), centre and inertia (linear), the first row held before
        its time and the last after. Every time is a stop of the flight.
      required:
      - t_s
      - mass_kg
      - cg_m
      properties:
        cg_m:
          type: array
          items:
            type: number
            format: double
          description: Centre of the propellant's mass at each time, m forward of the nozzle exit.
        inertia_kg_m2:
          type:
          - array
          - 'null'
          items:
            type: array
            items:
              type: number
              format: double
          description: |-
            Its [transverse, axial] inertia about its own centre at each time, kg·m² (default: a
            solid cylinder of the motor's `length_m` and `diameter_m`, which must then be given).
        mass_flow_kg_s:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: |-
            Its mass flow at each time, kg/s (≤ 0): the mass is then the cubic Hermite through the
            masses with these slopes, which must keep it falling between samples.
        mass_kg:
          type: array
          items:
            type: number
            format: double
          description: Propellant mass at each time, kg, never increasing.
        t_s:
          type: array
          items:
            type: number
            format: double
          description: Times from ignition, s, increasing; the last at or before burnout.
      additionalProperties: false
    RailButtonSpec:
      type: object
      description: |-
        A rail button. Its drag needs its height; without one it is OpenRocket's default 1010
        button scaled to the outer diameter (height = outer diameter, notch 0.82 of it, base and
        flange 0.21 of the height each).
      required:
      - kind
      - station_m
      - outer_diameter_m
      properties:
        base_height_m:
          type:
          - number
          - 'null'
          format: double
          description: Height of the standoff below the notch, m (default 0.21 of the height).
        cd_override:
          type:
          - number
          - 'null'
          format: double
          description: A drag coefficient on the reference area replacing this part's computed drag.
        finish:
          $ref: '#/components/schemas/FinishSpec'
          description: Surface finish (default regular paint, 60 µm).
        flange_height_m:
          type:
          - number
          - 'null'
          format: double
          description: Height of the flange above the notch, m (default 0.21 of the height).
        height_m:
          type:
          - number
          - 'null'
          format: double
          description: Height above the body, m (default the outer diameter).
        inner_diameter_m:
          type:
          - number
          - 'null'
          format: double
          description: Diameter of the notch, m (default 0.82 of the outer).
        kind:
          type: string
          enum:
          - rail_button
        mass_kg:
          type: number
          format: double
          description: Mass, kg.
        outer_diameter_m:
          type: number
          format: double
          description: Outer diameter, m.
        station_m:
          type: number
          format: double
          description: Station of its forward edge, m.
      additionalProperties: false
    RocketSpec:
      type: object
      description: The airframe.
      required:
      - components
      properties:
        aerodynamics:
          $ref: '#/components/schemas/AeroSpec'
          description: 'The aerodynamic model (default: everything computed from the components).'
        components:
          type: array
          items:
            $ref: '#/components/schemas/ComponentSpec'
          description: Components, ordered from the nose tip.
        mass_override:
          oneOf:
          - $ref: '#/components/schemas/MassOverrideSpec'
            description: Declared dry mass properties of everything but the motors, replacing the computed ones.
          - type: 'null'
        reference_diameter_m:
          type:
          - number
          - 'null'
          format: double
          description: 'Reference diameter, m (default: the largest body diameter).'
      additionalProperties: false
    Row:
      type: object
      description: |-
        Position, velocity, attitude and loads at one instant (a row, or an event's sample): SI,
        the centre of mass from the pad in the launch frame (east, north, up).
      required:
      - t_s
      - phase
      - east_m
      - north_m
      - up_m
      - height_agl_m
      - latitude_deg
      - longitude_deg
      - v_east_m_s
      - v_north_m_s
      - v_up_m_s
      - speed_m_s
      - q_wxyz
      - omega_rad_s
      - alpha_deg
      - mach
      - q_pa
      - thrust_n
      - mass_kg
      - cg_station_m
      - aero_force_body_n
      - accel_m_s2
      properties:
        accel_m_s2:
          type: number
          format: double
          description: |-
            Acceleration of the centre of dry mass, m/s² (kinematic: gravity's pull included, as
            the summary's `max_accel_m_s2`).
        aero_force_body_n:
          type: array
          items:
            type: number
            format: double
          description: Aerodynamic force in body axes, N.
        alpha_deg:
          type: number
          format: double
          description: Total angle of attack, degrees.
        cg_station_m:
          type: number
          format: double
          description: Centre of mass station, m aft of the nose tip.
        east_m:
          type: number
          format: double
          description: Centre of mass east of the pad, m.
        height_agl_m:
          type: number
          format: double
          description: Height above the pad's ellipsoidal height, m.
        latitude_deg:
          type: number
          format: double
          description: Geodetic latitude (WGS84), degrees.
        longitude_deg:
          type: number
          format: double
          description: Longitude (WGS84), degrees east.
        mach:
          type: number
          format: double
          description: Mach number.
        mass_kg:
          type: number
          format: double
          description: Mass, kg.
        north_m:
          type: number
          format: double
          description: North of the pad, m.
        omega_rad_s:
          type: array
          items:
            type: number
            format: double
          description: Body rates, rad/s.
        phase:
          $ref: '#/components/schemas/Phase'
          description: The phase.
        q_pa:
          type: number
          format: double
          description: Dynamic pressure, Pa.
        q_wxyz:
          type: array
          items:
            type: number
            format: double
          description: Attitude quaternion body → launch frame (w, x, y, z).
        speed_m_s:
          type: number
          format: double
          description: Speed, m/s.
        t_s:
          type: number
          format: double
          description: Time, s.
        thrust_n:
          type: number
          format: double
          description: Thrust, N.
        up_m:
          type: number
          format: double
          description: Up from the pad (launch frame), m.
        v_east_m_s:
          type: number
          format: double
          description: Velocity east, m/s.
        v_north_m_s:
          type: number
          format: double
          description: Velocity north, m/s.
        v_up_m_s:
          type: number
          format: double
          description: Velocity up, m/s.
    RunFailure:
      type: object
      description: Why a run failed.
      required:
      - cause
      - message
      properties:
        cause:
          type: string
          description: A short name of the cause, the key of the aggregate's `failed.by_cause`.
        message:
          type: string
          description: What went wrong.
    RunSchema:
      type: object
      description: One run of a sweep.
      required:
      - index
      - sampled
      properties:
        error:
          oneOf:
          - $ref: '#/components/schemas/RunFailure'
            description: Why it failed, when it did.
          - type: 'null'
        index:
          type: integer
          format: int64
          description: Run index, from 0.
          minimum: 0
        limits:
          oneOf:
          - $ref: '#/components/schemas/Verdict'
            description: The run against the site's limits, when the request gives them.
          - type: 'null'
        sampled:
          type: object
          description: Dispersion key → the value this run used (for `wind.*`, the draw as applied).
          additionalProperties:
            type: number
            format: double
          propertyNames:
            type: string
        summary:
          oneOf:
          - $ref: '#/components/schemas/Summary'
            description: The run's summary, when it flew.
          - type: 'null'
    Scale:
      type: string
      description: How a draw `d` changes a field's value `x`.
      enum:
      - absolute
      - relative
      - value
    SettingsSpec:
      type: object
      description: Integration settings and limits.
      properties:
        integrator:
          $ref: '#/components/schemas/IntegratorSpec'
          description: '`dormand_prince` (default) or `rk4`.'
        max_steps:
          type: integer
          format: int64
          description: Step limit.
          minimum: 0
        rk4_step_s:
          type: number
          format: double
          description: RK4 step, s.
        time_cap_s:
          type: number
          format: double
          description: Time cap, s.
        tolerance:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Relative and absolute tolerance (Dormand–Prince). When it is not given: 1e-8 for a
            flight (`FLIGHT_TOLERANCE`, the spec's), 1e-6 for each run of a sweep
            (`SWEEP_TOLERANCE`; decision 0014).
      additionalProperties: false
    StabilityLine:
      type: object
      description: |-
        The stability report (`hpr_engine::stability`): the centre of mass at liftoff and burnout,
        the centre of pressure and static margin against Mach, the liftoff mass and thrust-to-weight.
      required:
      - liftoff_mass_kg
      - cg_liftoff_station_m
      - cg_burnout_station_m
      - mach
      - cp_station_m
      - static_margin_liftoff_cal
      - static_margin_burnout_cal
      properties:
        cg_burnout_station_m:
          type: number
          format: double
          description: Centre of mass after the last burnout, m aft of the nose tip.
        cg_liftoff_station_m:
          type: number
          format: double
          description: Centre of mass at liftoff, m aft of the nose tip.
        cp_station_m:
          type: array
          items:
            type:
            - number
            - 'null'
            format: double
          description: The centre of pressure at each, m aft of the nose tip (null without a normal force).
        liftoff_mass_kg:
          type: number
          format: double
          description: Mass at liftoff, kg.
        mach:
          type: array
          items:
            type: number
            format: double
          description: The Mach numbers of the lists below.
        static_margin_burnout_cal:
          type: array
          items:
            type:
            - number
            - 'null'
            format: double
          description: The static margin after burnout at each, calibres.
        static_margin_liftoff_cal:
          type: array
          items:
            type:
            - number
            - 'null'
            format: double
          description: The static margin at liftoff at each, calibres.
        thrust_to_weight:
          type:
          - number
          - 'null'
          format: double
          description: 'The motors lit at the start: average thrust over the liftoff weight (null without one).'
    Stats:
      type: object
      description: Statistics of one quantity over the runs that have it.
      required:
      - count
      - percentiles
      properties:
        count:
          type: integer
          format: int64
          description: Runs with a value.
          minimum: 0
        max:
          type:
          - number
          - 'null'
          format: double
          description: Largest.
        mean:
          type:
          - number
          - 'null'
          format: double
          description: Mean.
        min:
          type:
          - number
          - 'null'
          format: double
          description: Smallest.
        percentiles:
          type: object
          description: Percentiles p1, p5, p10, p25, p50, p75, p90, p95, p99 (Hyndman and Fan 1996, type 7).
        std:
          type:
          - number
          - 'null'
          format: double
          description: Sample standard deviation (n − 1).
    Summary:
      type: object
      description: |-
        A flight's whole-flight numbers (the last line of `POST /flights`, each sweep run's
        summary, `hpr fly --format summary`). Speeds and accelerations are of the centre of dry
        mass; heights of the centre of mass above the pad's ellipsoidal height.
      required:
      - termination
      - max_speed_m_s
      - max_mach
      - max_accel_m_s2
      - max_accel_powered_m_s2
      - steps
      - evaluations
      - descent_rate_m_s
      - stability_mach
      - cp_station_m
      - static_margin_liftoff_cal
      - static_margin_burnout_cal
      properties:
        apogee_agl_m:
          type:
          - number
          - 'null'
          format: double
          description: Apogee of the centre of mass above the pad, m.
        apogee_east_m:
          type:
          - number
          - 'null'
          format: double
          description: East of the pad at apogee, m.
        apogee_latitude_deg:
          type:
          - number
          - 'null'
          format: double
          description: Latitude of the centre of mass at apogee (WGS84), degrees.
        apogee_longitude_deg:
          type:
          - number
          - 'null'
          format: double
          description: Longitude at apogee, degrees east.
        apogee_north_m:
          type:
          - number
          - 'null'
          format: double
          description: North of the pad at apogee, m.
        apogee_time_s:
          type:
          - number
          - 'null'
          format: double
          description: Time of apogee, s.
        burnout_time_s:
          type:
          - number
          - 'null'
          format: double
          description: Last burnout, s.
        cg_burnout_station_m:
          type:
          - number
          - 'null'
          format: double
          description: Centre of mass after the last burnout, m aft of the nose tip.
        cg_liftoff_station_m:
          type:
          - number
          - 'null'
          format: double
          description: Centre of mass at liftoff, m aft of the nose tip.
        cp_station_m:
          type: array
          items:
            type:
            - number
            - 'null'
            format: double
          description: The centre of pressure at each of them, m aft of the nose tip.
        descent_rate_m_s:
          type: array
          items:
            type:
            - number
            - 'null'
            format: double
          description: |-
            Per parachute, in the flight's order: the rate the height falls at the end of the
            stage it was the last to open (at the next opening or at ground contact), m/s; null
            if it never opened, or opened together with the next.
        evaluations:
          type: integer
          format: int64
          description: Derivative evaluations.
          minimum: 0
        impact_speed_m_s:
          type:
          - number
          - 'null'
          format: double
          description: Speed at ground contact, m/s.
        impact_time_s:
          type:
          - number
          - 'null'
          format: double
          description: Time of ground contact, s.
        impact_vertical_speed_m_s:
          type:
          - number
          - 'null'
          format: double
          description: |-
            The vertical part of the impact: the rate at which the centre of mass's height falls
            at ground contact, m/s (positive down).
        landing_east_m:
          type:
          - number
          - 'null'
          format: double
          description: East of the pad at landing, m.
        landing_latitude_deg:
          type:
          - number
          - 'null'
          format: double
          description: Latitude of the centre of mass at ground contact (WGS84), degrees.
        landing_longitude_deg:
          type:
          - number
          - 'null'
          format: double
          description: Longitude at ground contact, degrees east.
        landing_north_m:
          type:
          - number
          - 'null'
          format: double
          description: North of the pad at landing, m.
        liftoff_mass_kg:
          type:
          - number
          - 'null'
          format: double
          description: 'The stability report (docs/aerodynamics.md): mass at liftoff, kg.'
        max_accel_m_s2:
          type: number
          format: double
          description: Largest acceleration, m/s².
        max_accel_powered_m_s2:
          type: number
          format: double
          description: Largest acceleration while a motor burns, m/s².
        max_mach:
          type: number
          format: double
          description: Largest Mach number.
        max_speed_m_s:
          type: number
          format: double
          description: Largest speed, m/s.
        rail_exit_speed_m_s:
          type:
          - number
          - 'null'
          format: double
          description: Speed at rail exit, m/s.
        rail_exit_time_s:
          type:
          - number
          - 'null'
          format: double
          description: Rail exit time, s.
        stability_mach:
          type: array
          items:
            type:
            - number
            - 'null'
            format: double
          description: The Mach numbers the next three lists are given at.
        static_margin_burnout_cal:
          type: array
          items:
            type:
            - number
            - 'null'
            format: double
          description: The static margin after burnout at each of them, calibres.
        static_margin_cal:
          type:
          - number
          - 'null'
          format: double
          description: Static margin at liftoff, calibres.
        static_margin_liftoff_cal:
          type: array
          items:
            type:
            - number
            - 'null'
            format: double
          description: The static margin at liftoff at each of them, calibres.
        steps:
          type: integer
          format: int64
          description: Accepted steps.
          minimum: 0
        termination:
          $ref: '#/components/schemas/Termination'
          description: How it ended.
        thrust_to_weight:
          type:
          - number
          - 'null'
          format: double
          description: The average thrust of the motors lit at the start over the liftoff weight.
    SweepOutput:
      type: object
      description: What a sweep's stream carries.
      properties:
        format:
          $ref: '#/components/schemas/Format'
          description: How the sweep is written (default `ndjson`).
        progress_every:
          type: integer
          format: int64
          description: A progress line after every this many runs (and after the last). Default 100.
          minimum: 0
        units:
          $ref: '#/components/schemas/Units'
          description: Units of the `svg` picture (`si` or `imperial`); numbers on the wire stay SI.
      additionalProperties: false
    SweepRequest:
      type: object
      description: Body of `POST /sweeps` and the file `hpr sweep` reads.
      required:
      - runs
      - seed
      properties:
        dispersion:
          type: object
          description: |-
            What to perturb: a JSON Pointer into the flight (`/rocket/components/4/mass_kg`), or
            `launch.inclination_deg`, `launch.heading_deg`, `wind.east_m_s`, `wind.north_m_s` (the
            wind ones apply to the wind at every height, constant or table).
          additionalProperties:
            $ref: '#/components/schemas/Perturbation'
          propertyNames:
            type: string
        example:
          type:
          - string
          - 'null'
          description: The name of an embedded example.
        flight:
          oneOf:
          - $ref: '#/components/schemas/Flight'
            description: The flight (give this or `example`).
          - type: 'null'
        limits:
          oneOf:
          - $ref: '#/components/schemas/LimitsSpec'
            description: |-
              The site's limits: a waiver, a ceiling, keep-out areas. The aggregate counts the runs
              outside, above or inside each.
          - type: 'null'
        output:
          $ref: '#/components/schemas/SweepOutput'
          description: What the stream carries.
        overrides:
          type: object
          description: Values to set in the flight before the sweep, by JSON Pointer.
        runs:
          type: integer
          format: int64
          description: How many runs.
          minimum: 0
        seed:
          type: integer
          format: int64
          description: 'The seed: with the run index, it fixes each run''s draws.'
          minimum: 0
      additionalProperties: false
    SweepStreamLine:
      oneOf:
      - allOf:
        - $ref: '#/components/schemas/RunSchema'
          description: A run.
        - type: object
          required:
          - type
          properties:
            type:
              type: string
              enum:
              - run
        description: A run.
      - allOf:
        - $ref: '#/components/schemas/ProgressLine'
          description: Progress.
        - type: object
          required:
          - type
          properties:
            type:
              type: string
              enum:
              - progress
        description: Progress.
      - allOf:
        - $ref: '#/components/schemas/AggregateLine'
          description: The last line of a sweep that ran.
        - type: object
          required:
          - type
          properties:
            type:
              type: string
              enum:
              - aggregate
        description: The last line of a sweep that ran.
      - allOf:
        - $ref: '#/components/schemas/ErrorLineSchema'
          description: The last line of a stream that failed.
        - type: object
          required:
          - type
          properties:
            type:
              type: string
              enum:
              - error
        description: The last line of a stream that failed.
      description: One line of a sweep's stream, told by its `type`.
    Termination:
      type: string
      description: How a flight ended.
      enum:
      - ground_hit
      - no_liftoff
      - stalled_on_rail
      - time_cap
      - step_limit
    ThrustSpec:
      oneOf:
      - type: object
        description: Inline [[t, F], …] points, s and N.
        required:
        - points
        properties:
          points:
            type: array
            items:
              type: array
              items:
                type: number
                format: double
            description: Inline [[t, F], …] points, s and N.
      - type: object
        description: The text of a RASP `.eng` file, and which motor of it (default the first).
        required:
        - eng
        properties:
          eng:
            type: object
            description: The text of a RASP `.eng` file, and which motor of it (default the first).
            required:
            - text
            properties:
              designation:
                type:
                - string
                - 'null'
                description: Designation to pick.
              text:
                type: string
                description: File text.
      - type: object
        description: 'Two-column CSV text: time (s), thrust (N); a non-numeric first line is a header.'
        required:
        - csv
        properties:
          csv:
            type: string
            description: 'Two-column CSV text: time (s), thrust (N); a non-numeric first line is a header.'
      - type: object
        description: |-
          hpr's own parametric curve: a 5% rise, a linear burn from `start` to `end` of the
          average thrust, and a 5% tail-off, scaled to the total impulse.
        required:
        - parametric
        properties:
          parametric:
            type: object
            description: |-
              hpr's own parametric curve: a 5% rise, a linear burn from `start` to `end` of the
              average thrust, and a 5% tail-off, scaled to the total impulse.
            required:
            - total_impulse_ns
            - burn_time_s
            properties:
              burn_time_s:
                type: number
                format: double
                description: Burn time, s.
              start_over_average:
                type: number
                format: double
                description: Thrust at the start of the burn over the average (1 neutral, >1 regressive).
              total_impulse_ns:
                type: number
                format: double
                description: Total impulse, N·s.
      description: A thrust curve.
    TransitionSpec:
      type: object
      description: |-
        A transition (shoulder or boattail): a nose profile of base |r_aft − r_fore| standing on the
        smaller radius, tip at the smaller end; conical by default.
      required:
      - kind
      - station_m
      - length_m
      - fore_radius_m
      - aft_radius_m
      properties:
        aft_radius_m:
          type: number
          format: double
          description: Aft radius, m.
        cd_override:
          type:
          - number
          - 'null'
          format: double
          description: A drag coefficient on the reference area replacing this part's computed drag.
        finish:
          $ref: '#/components/schemas/FinishSpec'
          description: Surface finish (default regular paint, 60 µm).
        fore_radius_m:
          type: number
          format: double
          description: Forward radius, m.
        kind:
          type: string
          enum:
          - transition
        length_m:
          type: number
          format: double
          description: Length, m.
        mass:
          $ref: '#/components/schemas/PartMassSpec'
          description: Mass.
        shape:
          $ref: '#/components/schemas/NoseShapeSpec'
          description: Profile (default conical).
        station_m:
          type: number
          format: double
          description: Station of the forward end, m.
      additionalProperties: false
    TriangularSpec:
      type: object
      description: A triangular distribution.
      required:
      - low
      - mode
      - high
      properties:
        high:
          type: number
          format: double
          description: Upper bound.
        low:
          type: number
          format: double
          description: Lower bound.
        mode:
          type: number
          format: double
          description: Most likely value, within [low, high].
      additionalProperties: false
    TriggerSpec:
      oneOf:
      - type: string
        description: At apogee.
        enum:
        - apogee
      - type: object
        description: Coming down through this height above the pad, m.
        required:
        - height_m
        properties:
          height_m:
            type: number
            format: double
            description: Coming down through this height above the pad, m.
      - type: object
        description: At this flight time, s.
        required:
        - time_s
        properties:
          time_s:
            type: number
            format: double
            description: At this flight time, s.
      - type: object
        description: |-
          At a delay after the first event of a kind: `liftoff`, `rail_exit`, `burnout`,
          `apogee` or `parachute_open`.
        required:
        - after_event
        properties:
          after_event:
            type: object
            description: |-
              At a delay after the first event of a kind: `liftoff`, `rail_exit`, `burnout`,
              `apogee` or `parachute_open`.
            required:
            - event
            - delay_s
            properties:
              delay_s:
                type: number
                format: double
                description: Delay, s.
              event:
                type: string
                description: The event's name.
      - type: object
        description: |-
          When every condition given holds, in free flight or under another canopy: the vertical
          speed below a value and the height above the pad above another (either may be left out,
          not both). It fires when the last of them comes to hold, on the way up as well as down
          (a flight computer's "slow and high enough" rule).
        required:
        - conditions
        properties:
          conditions:
            type: object
            description: |-
              When every condition given holds, in free flight or under another canopy: the vertical
              speed below a value and the height above the pad above another (either may be left out,
              not both). It fires when the last of them comes to hold, on the way up as well as down
              (a flight computer's "slow and high enough" rule).
            properties:
              height_above_m:
                type:
                - number
                - 'null'
                format: double
                description: Fires only while the height above the pad is above this, m.
              vertical_speed_below_m_s:
                type:
                - number
                - 'null'
                format: double
                description: Fires only while the vertical speed is below this, m/s (positive up).
      - type: object
        description: After another parachute (by index) opens.
        required:
        - after_parachute
        properties:
          after_parachute:
            type: object
            description: After another parachute (by index) opens.
            required:
            - index
            - delay_s
            properties:
              delay_s:
                type: number
                format: double
                description: Delay, s.
              index:
                type: integer
                description: Index in `parachutes`.
                minimum: 0
      description: Parachute triggers.
    TubeFinSetSpec:
      type: object
      description: 'A set of tube fins: short tubes along the body, touching it, spaced evenly round it.'
      required:
      - kind
      - station_m
      - count
      - length_m
      - outer_radius_m
      - inner_radius_m
      - body_radius_m
      properties:
        body_radius_m:
          type: number
          format: double
          description: Body radius where they sit, m.
        cd_override:
          type:
          - number
          - 'null'
          format: double
          description: A drag coefficient on the reference area replacing this set's computed drag.
        count:
          type: integer
          format: int32
          description: Number of tubes, 1 to 64.
          maximum: 64
          minimum: 1
        finish:
          $ref: '#/components/schemas/FinishSpec'
          description: Surface finish (default regular paint, 60 µm).
        inner_radius_m:
          type: number
          format: double
          description: Inner radius of each tube, m.
        kind:
          type: string
          enum:
          - tube_fin_set
        length_m:
          type: number
          format: double
          description: Length of each tube, m.
        mass:
          $ref: '#/components/schemas/PartMassSpec'
          description: Mass of the whole set.
        outer_radius_m:
          type: number
          format: double
          description: Outer radius of each tube, m.
        roll_deg:
          type: number
          format: double
          description: Roll position of the first tube, degrees from x_B toward y_B (default 0).
        station_m:
          type: number
          format: double
          description: Station of the tubes' forward ends, m.
      additionalProperties: false
    UniformSpec:
      type: object
      description: A uniform distribution on [low, high].
      required:
      - low
      - high
      properties:
        high:
          type: number
          format: double
          description: Upper bound, >= low.
        low:
          type: number
          format: double
          description: Lower bound.
      additionalProperties: false
    Units:
      type: string
      description: |-
        The units numbers are shown in to people: SI on the wire always; the CLI's summary and the
        SVG plots may show feet (US waivers are in feet).
      enum:
      - si
      - imperial
    Verdict:
      type: object
      description: |-
        A flight against the site's limits (`limits` of the request). Unknown (null) where the
        flight did not land (waiver, keep-outs) or reach an apogee (ceiling).
      required:
      - stayed_inside
      - keep_out
      properties:
        above_ceiling:
          type:
          - boolean
          - 'null'
          description: The apogee went above the ceiling.
        inside_waiver:
          type:
          - boolean
          - 'null'
          description: Landed inside the waiver.
        keep_out:
          type: array
          items:
            $ref: '#/components/schemas/KeepOutVerdict'
          description: Each keep-out area, in the request's order.
        stayed_inside:
          type: boolean
          description: |-
            It landed, inside the waiver (if one is given), below the ceiling (if one is given) and
            in no keep-out area.
    WaiverSpec:
      oneOf:
      - type: object
        description: A circle.
        required:
        - circle
        properties:
          circle:
            type: object
            description: A circle.
            required:
            - radius_m
            properties:
              center_lon_lat_deg:
                type:
                - array
                - 'null'
                items:
                  type: number
                  format: double
                description: 'Its centre, [longitude, latitude] degrees (default: the pad).'
              radius_m:
                type: number
                format: double
                description: Radius, m.
      - type: object
        description: A GeoJSON polygon.
        required:
        - polygon
        properties:
          polygon:
            $ref: '#/components/schemas/Geometry'
            description: A GeoJSON polygon.
      description: The waiver's ground area.
    WarningCode:
      type: string
      description: What a warning is about.
      enum:
      - static_margin_low
      - static_margin_negative
      - fins_past_aft_end
      - rail_exit_speed_low
      - thrust_to_weight_low
    WarningLine:
      type: object
      description: |-
        A design warning: it does not stop the flight. In a flight's stream, the design's warnings
        come before the first line and a slow rail exit's after the `rail_exit` event.
      required:
      - code
      - message
      - value
      - threshold
      properties:
        code:
          $ref: '#/components/schemas/WarningCode'
          description: What it is about.
        message:
          type: string
          description: For a person.
        threshold:
          type: number
          format: double
          description: The threshold it is held to.
        value:
          type: number
          format: double
          description: The value found.
    WindSpec:
      oneOf:
      - type: object
        description: The same at every height.
        required:
        - constant
        properties:
          constant:
            type: object
            description: The same at every height.
            required:
            - east_m_s
            - north_m_s
            properties:
              east_m_s:
                type: number
                format: double
                description: Towards east, m/s.
              north_m_s:
                type: number
                format: double
                description: Towards north, m/s.
      - type: object
        description: A table against height above sea level.
        required:
        - table
        properties:
          table:
            type: object
            description: A table against height above sea level.
            required:
            - height_m
            - east_m_s
            - north_m_s
            properties:
              east_m_s:
                type: array
                items:
                  type: number
                  format: double
                description: Towards east, m/s.
              height_m:
                type: array
                items:
                  type: number
                  format: double
                description: Heights, m.
              north_m_s:
                type: array
                items:
                  type: number
                  format: double
                description: Towards north, m/s.
      - type: object
        description: |-
          The same at every height, as a forecast gives it: a speed and the direction it blows
          from, degrees clockwise from north (270: a west wind, blowing towards the east).
        required:
        - from
        properties:
          from:
            type: object
            description: |-
              The same at every height, as a forecast gives it: a speed and the direction it blows
              from, degrees clockwise from north (270: a west wind, blowing towards the east).
            required:
            - speed_m_s
            - from_deg
            properties:
              from_deg:
                type: number
                format: double
                description: Where it blows from, degrees clockwise from north.
              speed_m_s:
                type: number
                format: double
                description: Speed, m/s, >= 0.
      description: 'The wind (where it blows to: east and north components).'
