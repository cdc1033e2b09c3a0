components:
  schemas:
    AeroLine:
      description: One line of the table's stream, told by its `type`.
      oneOf:
      - allOf:
        - $ref: '#/components/schemas/StabilityLine'
          description: The stability report.
        - properties:
            type:
              enum:
              - stability
              type: string
          required:
          - type
          type: object
        description: The stability report.
      - allOf:
        - $ref: '#/components/schemas/WarningLine'
          description: A design warning.
        - properties:
            type:
              enum:
              - warning
              type: string
          required:
          - type
          type: object
        description: A design warning.
      - allOf:
        - $ref: '#/components/schemas/CoefficientsLine'
          description: The coefficients at one Mach number and angle.
        - properties:
            type:
              enum:
              - coefficients
              type: string
          required:
          - type
          type: object
        description: The coefficients at one Mach number and angle.
    AeroRequest:
      additionalProperties: false
      description: The body of `POST /aerodynamics`.
      properties:
        alpha_deg:
          description: Angles of attack, degrees, each in [0, 90] (default 0 and 2).
          items:
            format: double
            type: number
          type:
          - array
          - 'null'
        example:
          description: The name of an embedded example (see `GET /examples`).
          type:
          - string
          - 'null'
        flight:
          oneOf:
          - $ref: '#/components/schemas/Flight'
            description: The flight whose rocket is tabulated (give this or `example`).
          - type: 'null'
        mach:
          description: Mach numbers, each in [0, 5) (default OpenRocket's 0.05 … 3).
          items:
            format: double
            type: number
          type:
          - array
          - 'null'
        overrides:
          description: Values to set in the flight, by JSON Pointer (RFC 6901).
          type: object
      type: object
    AeroSpec:
      additionalProperties: false
      description: |-
        The aerodynamics. With nothing given, drag, normal force and roll are all computed from the
        components (docs/aerodynamics.md); a declared drag table or normal-force table replaces the
        computed one.
      properties:
        body_lift:
          description: |-
            Body lift (tubes, noses and transitions, growing with sin²α) in the computed normal
            force (default true); RocketPy has none.
          type: boolean
        drag_factor:
          description: |-
            A multiplier on the drag, declared or computed (default 1): a sweep disperses a real
            curve by dispersing this one factor.
          format: double
          type: number
        normal_force:
          $ref: '#/components/schemas/NormalForceSpec'
          description: The normal-force model (default `computed`).
        normal_force_factor:
          description: A multiplier on the normal force, computed or declared (default 1).
          format: double
          type: number
        perfect_finish:
          description: |-
            A perfectly finished rocket: a laminar boundary layer below Re 5·10⁵ and roughness only
            above Re 10⁶ (OpenRocket's "perfect finish"; default false, fully turbulent).
          type: boolean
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
      type: object
    AggregateLine:
      description: The last line of a sweep.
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
          description: Runs.
          format: int64
          minimum: 0
          type: integer
        succeeded:
          description: Runs with a summary.
          format: int64
          minimum: 0
          type: integer
        terminations:
          description: Successful runs by termination.
          type: object
        tolerance:
          description: |-
            The runs' integration tolerance (rtol = atol; `SWEEP_TOLERANCE`, 1e-6, unless the
            flight's settings give one); absent for RK4.
          format: double
          type:
          - number
          - 'null'
        type:
          description: Always `aggregate`.
          type: string
      required:
      - type
      - runs
      - succeeded
      - failed
      - terminations
      - apogee_agl_m
      - landing
      type: object
    AirBrakesSpec:
      additionalProperties: false
      description: An air brake.
      properties:
        cd:
          description: |-
            C_D at each level (rows) and Mach number (columns), on `reference_area_m2`, read between
            its points by `interpolation`.
          items:
            items:
              format: double
              type: number
            type: array
          type: array
        clamp:
          description: Clamp the sampled levels to [0, 1] (default); without it a level outside is an error.
          type: boolean
        controller_rate_hz:
          description: |-
            The controller's rate, Hz: it samples the schedule at t = 0, 1/rate, 2/rate, … and holds
            each level until the next sample.
          format: double
          type: number
        interpolation:
          $ref: '#/components/schemas/BrakeInterpolationSpec'
          description: |-
            How `cd` is read between its points: `bilinear` (default; held beyond the edges) or
            `shepard` (RocketPy's default for a two-input table, to fly a RocketPy model as it does).
        levels:
          description: Deployment levels of the table's rows (0 retracted, 1 fully out), increasing.
          items:
            format: double
            type: number
          type: array
        mach:
          description: Mach numbers of the table's columns, increasing.
          items:
            format: double
            type: number
          type: array
        mode:
          $ref: '#/components/schemas/BrakeModeSpec'
          description: |-
            `replace`: while deployed, the brake's C_D·A stands for the whole rocket's drag (its table
            is the rocket's drag with the brakes out); `add`: it adds to the rocket's.
        name:
          description: Name.
          type: string
        reference_area_m2:
          description: 'The area the coefficients refer to, m² (default: the rocket''s reference area).'
          format: double
          type:
          - number
          - 'null'
        schedule:
          description: 'The schedule: [time s, level] points, interpolated linearly, held beyond the ends.'
          items:
            items:
              format: double
              type: number
            type: array
          type: array
      required:
      - levels
      - mach
      - cd
      - mode
      - schedule
      - controller_rate_hz
      type: object
    AtmosphereSpec:
      description: The atmosphere.
      oneOf:
      - description: US Standard Atmosphere 1976.
        enum:
        - isa
        type: string
      - description: A table against height above sea level.
        properties:
          table:
            description: A table against height above sea level.
            properties:
              height_m:
                description: Heights, m.
                items:
                  format: double
                  type: number
                type: array
              pressure_pa:
                description: Pressures, Pa.
                items:
                  format: double
                  type: number
                type: array
              temperature_k:
                description: Temperatures, K.
                items:
                  format: double
                  type: number
                type: array
            required:
            - height_m
            - pressure_pa
            - temperature_k
            type: object
        required:
        - table
        type: object
    BodyTubeSpec:
      additionalProperties: false
      description: A body tube.
      properties:
        cd_override:
          description: A drag coefficient on the reference area replacing this part's computed drag.
          format: double
          type:
          - number
          - 'null'
        finish:
          $ref: '#/components/schemas/FinishSpec'
          description: Surface finish (default regular paint, 60 µm).
        kind:
          enum:
          - body_tube
          type: string
        length_m:
          description: Length, m.
          format: double
          type: number
        mass:
          $ref: '#/components/schemas/PartMassSpec'
          description: Mass.
        radius_m:
          description: Outer radius, m.
          format: double
          type: number
        station_m:
          description: Station of the forward end, m.
          format: double
          type: number
      required:
      - kind
      - station_m
      - length_m
      - radius_m
      type: object
    BrakeInterpolationSpec:
      description: How a brake's drag table is read between its points (decision 0016).
      enum:
      - bilinear
      - shepard
      type: string
    BrakeModeSpec:
      description: Replace or add.
      enum:
      - replace
      - add
      type: string
    CdSpec:
      description: 'A drag coefficient: a constant, or a table of [Mach, C_D] pairs (linear, constant beyond).'
      oneOf:
      - description: One value.
        format: double
        type: number
      - description: '[[Mach, C_D], …].'
        items:
          items:
            format: double
            type: number
          type: array
        type: array
    CeilingSpec:
      additionalProperties: false
      description: 'The ceiling: the apogee may not go above it.'
      properties:
        altitude_m:
          description: 'The altitude, m (SI on the wire: 3,048 m is 10,000 ft).'
          format: double
          type: number
        datum:
          $ref: '#/components/schemas/Datum'
          description: What it is measured from.
      required:
      - altitude_m
      - datum
      type: object
    CoefficientsLine:
      description: |-
        The coefficients at one Mach number and angle of attack, on the reference area and length,
        at ISA sea level (docs/aerodynamics.md, Reports).
      properties:
        alpha_deg:
          description: Angle of attack, degrees.
          format: double
          type: number
        c_l0:
          description: Roll forcing from the cant.
          format: double
          type: number
        c_lp:
          description: Roll damping per unit p d/2V.
          format: double
          type: number
        c_mq:
          description: Pitch damping per unit q d/2V about `cg_station_m`, from the components' local flows.
          format: double
          type: number
        ca:
          description: Axial-force coefficient at α.
          format: double
          type: number
        cd_base:
          description: Its base drag (computed drag).
          format: double
          type:
          - number
          - 'null'
        cd_friction:
          description: Its skin friction (computed drag; null for a declared one).
          format: double
          type:
          - number
          - 'null'
        cd_pressure:
          description: Its pressure drag (computed drag).
          format: double
          type:
          - number
          - 'null'
        cd_total:
          description: Drag coefficient at α = 0.
          format: double
          type: number
        cg_station_m:
          description: The centre of mass the moments are about (liftoff), m aft of the nose tip.
          format: double
          type: number
        cn:
          description: Normal-force coefficient at α.
          format: double
          type: number
        cn_alpha_per_rad:
          description: 'Normal-force slope per radian: the small-angle sum at α = 0, C_N/α above.'
          format: double
          type: number
        cp_station_m:
          description: Centre of pressure, m aft of the nose tip (null without a normal force).
          format: double
          type:
          - number
          - 'null'
        mach:
          description: Mach number.
          format: double
          type: number
        reynolds:
          description: Reynolds number on the rocket's length (computed drag), or null.
          format: double
          type:
          - number
          - 'null'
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
      type: object
    ComponentSpec:
      description: One airframe component, `kind`-tagged; `station_m` is its forward end, m aft of the nose tip.
      discriminator:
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
        propertyName: kind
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
    CrossSectionSpec:
      description: A fin's cross-section.
      enum:
      - square
      - rounded
      - airfoil
      type: string
    Datum:
      description: Where a ceiling's altitude is measured from.
      enum:
      - agl
      - msl
      - wgs84
      type: string
    Ellipse:
      description: One k-sigma landing ellipse.
      properties:
        east_north_m:
          description: The ellipse as a closed polygon of [east, north] points from the pad, m.
          items:
            items:
              format: double
              type: number
            type: array
          type: array
        lat_lon_deg:
          description: The same polygon as [latitude, longitude], degrees (heights ignored).
          items:
            items:
              format: double
              type: number
            type: array
          type: array
        lon_lat_deg:
          description: The same polygon as [longitude, latitude], degrees, the order of GeoJSON and KML.
          items:
            items:
              format: double
              type: number
            type: array
          type: array
        major_axis_bearing_deg:
          description: Bearing of the major axis, degrees clockwise from north, in [0, 180).
          format: double
          type: number
        probability:
          description: 'The probability a 2-D normal landing falls inside: 1 − exp(−k²/2).'
          format: double
          type: number
        semi_major_m:
          description: Semi-major axis, m.
          format: double
          type: number
        semi_minor_m:
          description: Semi-minor axis, m.
          format: double
          type: number
        sigma:
          description: k.
          format: int32
          minimum: 0
          type: integer
      required:
      - sigma
      - probability
      - semi_major_m
      - semi_minor_m
      - major_axis_bearing_deg
      - east_north_m
      - lat_lon_deg
      - lon_lat_deg
      type: object
    EllipticalFinSetSpec:
      additionalProperties: false
      description: 'A set of elliptical fins: half an ellipse on the root chord.'
      properties:
        body_radius_m:
          description: Body radius at the root, m.
          format: double
          type: number
        cant_deg:
          description: Cant, degrees.
          format: double
          type: number
        cd_override:
          description: A drag coefficient on the reference area replacing this set's computed drag.
          format: double
          type:
          - number
          - 'null'
        count:
          description: Number of fins, 1 to 64.
          format: int32
          maximum: 64
          minimum: 1
          type: integer
        cross_section:
          $ref: '#/components/schemas/CrossSectionSpec'
          description: Cross-section of the edges (default square).
        finish:
          $ref: '#/components/schemas/FinishSpec'
          description: Surface finish (default regular paint, 60 µm).
        kind:
          enum:
          - elliptical_fin_set
          type: string
        mass:
          $ref: '#/components/schemas/PartMassSpec'
          description: Mass of the whole set.
        roll_deg:
          description: Roll position of the first fin, degrees from x_B toward y_B (default 0).
          format: double
          type: number
        root_chord_m:
          description: Root chord, m.
          format: double
          type: number
        section_lift_slope_per_rad:
          description: Section lift slope, per radian (default 2π, a flat plate).
          format: double
          type:
          - number
          - 'null'
        span_m:
          description: Span, m.
          format: double
          type: number
        station_m:
          description: Station of the root chord's leading edge, m.
          format: double
          type: number
        thickness_m:
          description: Thickness, m.
          format: double
          type: number
      required:
      - kind
      - station_m
      - count
      - root_chord_m
      - span_m
      - body_radius_m
      type: object
    EnvironmentSpec:
      additionalProperties: false
      description: The environment.
      properties:
        atmosphere:
          $ref: '#/components/schemas/AtmosphereSpec'
          description: The atmosphere.
        earth_rotation:
          description: |-
            Whether the Earth turns under the flight (Coriolis force), default true. With a constant
            gravity, true keeps the WGS84 ellipsoid and its rotation with gravity of that magnitude
            along the normal; false gives a flat, non-rotating Earth.
          type: boolean
        elevation_m:
          description: |-
            Site elevation above sea level, m (ellipsoidal height minus the geoid undulation). Give
            this or `ellipsoidal_height_m`.
          format: double
          type:
          - number
          - 'null'
        ellipsoidal_height_m:
          description: |-
            Site height above the WGS84 ellipsoid, m (what a GNSS receiver reports). Give this or
            `elevation_m`.
          format: double
          type:
          - number
          - 'null'
        geoid_undulation_m:
          description: 'Geoid undulation N, m: the height of sea level above the ellipsoid at the site.'
          format: double
          type: number
        gravity:
          $ref: '#/components/schemas/GravitySpec'
          description: 'Gravity: `normal` (WGS84 Somigliana, default) or a constant in m/s².'
        latitude_deg:
          description: Geodetic latitude, degrees.
          format: double
          type: number
        longitude_deg:
          description: Longitude, degrees east.
          format: double
          type: number
        wind:
          $ref: '#/components/schemas/WindSpec'
          description: The wind.
      required:
      - latitude_deg
      - longitude_deg
      type: object
    ErrorBody:
      description: The body of every error response.
      properties:
        error:
          $ref: '#/components/schemas/ErrorDetail'
          description: The error.
      required:
      - error
      type: object
    ErrorCode:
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
      type: string
    ErrorDetail:
      description: The error's details.
      properties:
        code:
          $ref: '#/components/schemas/ErrorCode'
          description: What kind of error.
        path:
          description: The JSON path of the field at fault (`flight.rocket.components[2].span_m`), when one is.
          type:
          - string
          - 'null'
        reason:
          description: Why, in words.
          type: string
      required:
      - code
      - reason
      type: object
    ErrorLineSchema:
      description: The line that ends a stream that failed after its 200.
      properties:
        message:
          description: What failed.
          type: string
      required:
      - message
      type: object
    EventDetail:
      description: Which motor, parachute or user event an event is about.
      oneOf:
      - description: A burnout's motor.
        properties:
          motor:
            description: Index in `motors`.
            minimum: 0
            type: integer
        required:
        - motor
        type: object
      - description: A parachute's trigger or opening.
        properties:
          parachute:
            description: Index in `parachutes`.
            minimum: 0
            type: integer
        required:
        - parachute
        type: object
      - description: A user event's name.
        properties:
          name:
            description: Its name.
            type: string
        required:
        - name
        type: object
    EventHead:
      description: An event's name and detail (the line carries the sample's [`Row`] fields after them).
      properties:
        detail:
          oneOf:
          - $ref: '#/components/schemas/EventDetail'
            description: The motor, parachute or name, for the events that have one.
          - type: 'null'
        event:
          $ref: '#/components/schemas/EventName'
          description: What happened.
      required:
      - event
      type: object
    EventName:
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
      type: string
    EventSchema:
      allOf:
      - $ref: '#/components/schemas/EventHead'
        description: The event.
      - $ref: '#/components/schemas/Row'
        description: The sample.
      description: 'An event line: what happened, then the sample at its time (a row''s fields).'
    ExampleInfo:
      description: An embedded example's name and description.
      properties:
        about:
          description: One line about it.
          type: string
        name:
          description: 'Name, for `GET /examples/{name}` and `{"example": name}`.'
          type: string
      required:
      - name
      - about
      type: object
    Failed:
      description: Failed runs.
      properties:
        by_cause:
          description: By cause.
          type: object
        total:
          description: All failed runs.
          format: int64
          minimum: 0
          type: integer
      required:
      - total
      - by_cause
      type: object
    Feature:
      description: |-
        A GeoJSON feature (RFC 7946 §3.2); `properties.kind` says what it is (`pad`, `track`,
        `event`, `apogee`, `landing`, `summary`, `ellipse`, ...).
      properties:
        geometry:
          description: |-
            A Point, LineString or Polygon on WGS84, [longitude, latitude, height above the
            ellipsoid]; null for the summary.
          type:
          - object
          - 'null'
        properties:
          description: What it is and its numbers.
          type: object
        type:
          description: Always `Feature`.
          type: string
      required:
      - type
      - properties
      type: object
    FeatureCollection:
      description: The `geojson` output (RFC 7946 §3.3).
      properties:
        aggregate:
          oneOf:
          - $ref: '#/components/schemas/AggregateLine'
            description: A sweep's aggregate (a foreign member, RFC 7946 §6.1).
          - type: 'null'
        error:
          description: Why a stream that failed after it started ended.
          type:
          - string
          - 'null'
        features:
          description: The features.
          items:
            $ref: '#/components/schemas/Feature'
          type: array
        type:
          description: Always `FeatureCollection`.
          type: string
      required:
      - type
      - features
      type: object
    FinSetSpec:
      additionalProperties: false
      description: A set of trapezoidal fins.
      properties:
        body_radius_m:
          description: Body radius at the root, m.
          format: double
          type: number
        cant_deg:
          description: Cant, degrees.
          format: double
          type: number
        cd_override:
          description: A drag coefficient on the reference area replacing this set's computed drag.
          format: double
          type:
          - number
          - 'null'
        count:
          description: Number of fins, 1 to 64.
          format: int32
          maximum: 64
          minimum: 1
          type: integer
        cross_section:
          $ref: '#/components/schemas/CrossSectionSpec'
          description: Cross-section of the edges (default square).
        finish:
          $ref: '#/components/schemas/FinishSpec'
          description: Surface finish (default regular paint, 60 µm).
        kind:
          enum:
          - fin_set
          type: string
        mass:
          $ref: '#/components/schemas/PartMassSpec'
          description: Mass of the whole set.
        roll_deg:
          description: Roll position of the first fin, degrees from x_B toward y_B (default 0).
          format: double
          type: number
        root_chord_m:
          description: Root chord, m.
          format: double
          type: number
        section_lift_slope_per_rad:
          description: Section lift slope, per radian (default 2π, a flat plate).
          format: double
          type:
          - number
          - 'null'
        span_m:
          description: Span, m.
          format: double
          type: number
        station_m:
          description: Station of the root chord's leading edge, m.
          format: double
          type: number
        sweep_m:
          description: Leading-edge sweep length, m.
          format: double
          type: number
        thickness_m:
          description: Thickness, m.
          format: double
          type: number
        tip_chord_m:
          description: Tip chord, m.
          format: double
          type: number
      required:
      - kind
      - station_m
      - count
      - root_chord_m
      - tip_chord_m
      - span_m
      - body_radius_m
      type: object
    FinishName:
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
      type: string
    FinishSpec:
      description: |-
        A surface finish: one of OpenRocket's named finishes (its roughness heights, after Hoerner
        1965) or a roughness height.
      oneOf:
      - $ref: '#/components/schemas/FinishName'
        description: A named finish.
      - description: An equivalent sand-grain roughness height.
        properties:
          roughness_m:
            description: m.
            format: double
            type: number
        required:
        - roughness_m
        type: object
    Flight:
      additionalProperties: false
      description: A whole flight.
      properties:
        air_brakes:
          description: Air brakes, deployed on a schedule.
          items:
            $ref: '#/components/schemas/AirBrakesSpec'
          type: array
        environment:
          $ref: '#/components/schemas/EnvironmentSpec'
          description: Site, gravity, air, wind.
        launch:
          $ref: '#/components/schemas/LaunchSpec'
          description: The rail.
        motors:
          description: The motors.
          items:
            $ref: '#/components/schemas/MotorSpec'
          type: array
        parachutes:
          description: Recovery.
          items:
            $ref: '#/components/schemas/ParachuteSpec'
          type: array
        rocket:
          $ref: '#/components/schemas/RocketSpec'
          description: The airframe and its aerodynamics.
        settings:
          $ref: '#/components/schemas/SettingsSpec'
          description: Integration settings and limits.
      required:
      - rocket
      - motors
      - environment
      - launch
      type: object
    FlightOutput:
      additionalProperties: false
      description: What a flight's stream carries.
      properties:
        fields:
          description: |-
            Which fields a row line keeps (all when absent; `type` always). Event lines and the
            summary keep all theirs.
          items:
            type: string
          type:
          - array
          - 'null'
        format:
          $ref: '#/components/schemas/Format'
          description: How the flight is written (default `ndjson`).
        rows_every_s:
          description: 'Seconds between rows: 0 for none, else at least 1e-6. Default 0.1, as `hpr fly`.'
          format: double
          minimum: 0
          type: number
        units:
          $ref: '#/components/schemas/Units'
          description: Units of the `svg` plots (`si` or `imperial`); numbers on the wire stay SI.
      type: object
    FlightRequest:
      additionalProperties: false
      description: 'Body of `POST /flights`: a whole flight, or an embedded example with overrides.'
      oneOf:
      - not:
          required:
          - example
        required:
        - flight
      - not:
          required:
          - flight
        required:
        - example
      properties:
        example:
          description: The name of an embedded example (see `GET /examples`).
          type:
          - string
          - 'null'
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
          description: |-
            Values to set in the flight, by JSON Pointer (RFC 6901), e.g.
            `{"/launch/inclination_deg": 85}`.
          type: object
      type: object
    FlightStreamLine:
      description: One line of a flight's stream, told by its `type`.
      oneOf:
      - allOf:
        - $ref: '#/components/schemas/EventSchema'
          description: An event.
        - properties:
            type:
              enum:
              - event
              type: string
          required:
          - type
          type: object
        description: An event.
      - allOf:
        - $ref: '#/components/schemas/Row'
          description: A row.
        - properties:
            type:
              enum:
              - row
              type: string
          required:
          - type
          type: object
        description: A row.
      - allOf:
        - $ref: '#/components/schemas/Summary'
          description: The last line of a flight that ran.
        - properties:
            type:
              enum:
              - summary
              type: string
          required:
          - type
          type: object
        description: The last line of a flight that ran.
      - allOf:
        - $ref: '#/components/schemas/ErrorLineSchema'
          description: The last line of a stream that failed.
        - properties:
            type:
              enum:
              - error
              type: string
          required:
          - type
          type: object
        description: The last line of a stream that failed.
      - allOf:
        - $ref: '#/components/schemas/WarningLine'
          description: 'A design warning: before the first line, or after the `rail_exit` event it is about.'
        - properties:
            type:
              enum:
              - warning
              type: string
          required:
          - type
          type: object
        description: 'A design warning: before the first line, or after the `rail_exit` event it is about.'
    Format:
      description: How a flight or a sweep is written.
      enum:
      - ndjson
      - csv
      - geojson
      - kml
      - svg
      type: string
    Fraction:
      description: A fraction of runs, with its 95 % Wilson interval.
      properties:
        count:
          description: Runs counted.
          format: int64
          minimum: 0
          type: integer
        fraction:
          description: count / of.
          format: double
          type:
          - number
          - 'null'
        of:
          description: Out of these (the runs that landed, or that reached an apogee for the ceiling).
          format: int64
          minimum: 0
          type: integer
        wilson_95:
          description: The 95 % Wilson score interval of the fraction, [low, high].
          items:
            format: double
            type: number
          type:
          - array
          - 'null'
      required:
      - count
      - of
      type: object
    FreeFormFinSetSpec:
      additionalProperties: false
      description: |-
        A set of free-form fins: one fin's outline as points (x aft of the root's leading edge,
        y out from the root), from [0, 0] round to the root's trailing edge [c_r, 0].
      properties:
        body_radius_m:
          description: Body radius at the root, m.
          format: double
          type: number
        cant_deg:
          description: Cant, degrees.
          format: double
          type: number
        cd_override:
          description: A drag coefficient on the reference area replacing this set's computed drag.
          format: double
          type:
          - number
          - 'null'
        count:
          description: Number of fins, 1 to 64.
          format: int32
          maximum: 64
          minimum: 1
          type: integer
        cross_section:
          $ref: '#/components/schemas/CrossSectionSpec'
          description: Cross-section of the edges (default square).
        finish:
          $ref: '#/components/schemas/FinishSpec'
          description: Surface finish (default regular paint, 60 µm).
        kind:
          enum:
          - free_form_fin_set
          type: string
        mass:
          $ref: '#/components/schemas/PartMassSpec'
          description: Mass of the whole set.
        points_m:
          description: The outline's points [x, y], m.
          items:
            items:
              format: double
              type: number
            type: array
          type: array
        roll_deg:
          description: Roll position of the first fin, degrees from x_B toward y_B (default 0).
          format: double
          type: number
        section_lift_slope_per_rad:
          description: Section lift slope, per radian (default 2π, a flat plate).
          format: double
          type:
          - number
          - 'null'
        station_m:
          description: Station of the root chord's leading edge, m.
          format: double
          type: number
        thickness_m:
          description: Thickness, m.
          format: double
          type: number
      required:
      - kind
      - station_m
      - count
      - points_m
      - body_radius_m
      type: object
    FreeStartSpec:
      additionalProperties: false
      description: |-
        A state to start the flight from, in free flight: the fields a flight's rows give (the
        launch frame from the pad: east, north, up), at a time on the flight's own clock.
      properties:
        east_m:
          description: The point east of the pad, m.
          format: double
          type: number
        north_m:
          description: North of the pad, m.
          format: double
          type: number
        omega_rad_s:
          description: Body rates, rad/s.
          items:
            format: double
            type: number
          type: array
        point:
          $ref: '#/components/schemas/StartPointSpec'
          description: The point the position and velocity are of.
        q_wxyz:
          description: |-
            Attitude quaternion body → launch frame (w, x, y, z), of unit length within 1e-3 (it is
            normalized).
          items:
            format: double
            type: number
          type: array
        t_s:
          description: |-
            Time of the start, s, on the clock the motors' `ignition_s` and the parachutes' times
            use: a motor whose burn is over by then has burnt out.
          format: double
          type: number
        up_m:
          description: Up from the pad (launch frame), m.
          format: double
          type: number
        v_east_m_s:
          description: Its velocity east, m/s.
          format: double
          type: number
        v_north_m_s:
          description: North, m/s.
          format: double
          type: number
        v_up_m_s:
          description: Up, m/s.
          format: double
          type: number
      required:
      - t_s
      - east_m
      - north_m
      - up_m
      - v_east_m_s
      - v_north_m_s
      - v_up_m_s
      - q_wxyz
      type: object
    Geometry:
      description: |-
        A GeoJSON polygon geometry (RFC 7946 §3.1.6–3.1.7): rings of [longitude, latitude]
        positions (a third number, a height, is allowed and ignored), the first the outer boundary
        and the others holes.
      oneOf:
      - description: One polygon.
        properties:
          coordinates:
            description: Its rings.
            items:
              items:
                items:
                  format: double
                  type: number
                type: array
              type: array
            type: array
          type:
            enum:
            - Polygon
            type: string
        required:
        - coordinates
        - type
        type: object
      - description: Several.
        properties:
          coordinates:
            description: Each polygon's rings.
            items:
              items:
                items:
                  items:
                    format: double
                    type: number
                  type: array
                type: array
              type: array
            type: array
          type:
            enum:
            - MultiPolygon
            type: string
        required:
        - coordinates
        - type
        type: object
    GrainsSpec:
      additionalProperties: false
      description: Grain data (RocketPy `SolidMotor`).
      properties:
        cg_m:
          description: Centre of the grain stack, m forward of the nozzle exit.
          format: double
          type: number
        count:
          description: Grain count.
          format: int32
          minimum: 0
          type: integer
        density_kg_m3:
          description: Density, kg/m³.
          format: double
          type: number
        initial_height_m:
          description: Initial height, m.
          format: double
          type: number
        initial_inner_radius_m:
          description: Initial inner radius, m.
          format: double
          type: number
        outer_radius_m:
          description: Outer radius, m.
          format: double
          type: number
        separation_m:
          description: Separation, m.
          format: double
          type: number
      required:
      - count
      - density_kg_m3
      - outer_radius_m
      - initial_inner_radius_m
      - initial_height_m
      - separation_m
      - cg_m
      type: object
    GravitySpec:
      description: Gravity.
      oneOf:
      - description: WGS84 normal gravity.
        enum:
        - normal
        type: string
      - description: Constant, m/s².
        properties:
          constant_m_s2:
            description: Constant, m/s².
            format: double
            type: number
        required:
        - constant_m_s2
        type: object
    Health:
      description: Health and readiness.
      properties:
        status:
          description: '`ok`, `ready`.'
          type: string
      required:
      - status
      type: object
    IntegratorSpec:
      description: Integrators.
      enum:
      - dormand_prince
      - rk4
      type: string
    KeepOutFraction:
      description: The runs inside one keep-out area.
      properties:
        inside:
          $ref: '#/components/schemas/Fraction'
          description: Runs that landed inside it, of those that landed.
        name:
          description: The area's name.
          type: string
      required:
      - name
      - inside
      type: object
    KeepOutSpec:
      description: |-
        A keep-out area: a GeoJSON Feature with a polygon geometry (its `properties.name` names it),
        or a bare polygon geometry.
      oneOf:
      - description: A Feature.
        properties:
          geometry:
            $ref: '#/components/schemas/Geometry'
            description: The area.
          properties:
            description: '`name`, optional.'
            type:
            - object
            - 'null'
          type:
            description: Always `Feature`.
            type: string
        required:
        - type
        - geometry
        type: object
      - $ref: '#/components/schemas/Geometry'
        description: A geometry.
    KeepOutVerdict:
      description: A flight against one keep-out area.
      properties:
        inside:
          description: Landed inside it.
          type:
          - boolean
          - 'null'
        name:
          description: The area's name.
          type: string
      required:
      - name
      type: object
    Landing:
      description: The landing points' statistics.
      properties:
        count:
          description: Runs that landed.
          format: int64
          minimum: 0
          type: integer
        covariance_m2:
          description: 'Sample covariance of (east, north), m²: [[ee, en], [en, nn]].'
          items:
            items:
              format: double
              type: number
            type: array
          type:
          - array
          - 'null'
        east_m:
          $ref: '#/components/schemas/Stats'
          description: East of the pad, m.
        ellipses:
          description: The 1σ, 2σ and 3σ ellipses (none with fewer than two landings).
          items:
            $ref: '#/components/schemas/Ellipse'
          type: array
        north_m:
          $ref: '#/components/schemas/Stats'
          description: North of the pad, m.
        pad_circle_99_m:
          description: The radius of the smallest circle around the pad that holds 99 % of the landings, m.
          format: double
          type:
          - number
          - 'null'
      required:
      - count
      - east_m
      - north_m
      - ellipses
      type: object
    LaunchLugSpec:
      additionalProperties: false
      description: |-
        A launch lug: a short tube on the body. Its drag needs its diameters; without them it is
        OpenRocket's default lug (10 mm outside, a 1 mm wall).
      properties:
        cd_override:
          description: A drag coefficient on the reference area replacing this part's computed drag.
          format: double
          type:
          - number
          - 'null'
        finish:
          $ref: '#/components/schemas/FinishSpec'
          description: Surface finish (default regular paint, 60 µm).
        inner_diameter_m:
          description: Inner diameter, m (default the outer less 2 mm).
          format: double
          type:
          - number
          - 'null'
        kind:
          enum:
          - launch_lug
          type: string
        length_m:
          description: Length, m.
          format: double
          type: number
        mass_kg:
          description: Mass, kg.
          format: double
          type: number
        outer_diameter_m:
          description: Outer diameter, m (default 0.010).
          format: double
          type:
          - number
          - 'null'
        station_m:
          description: Station of its forward end, m.
          format: double
          type: number
      required:
      - kind
      - station_m
      - length_m
      type: object
    LaunchSpec:
      additionalProperties: false
      description: The rail.
      properties:
        free_start:
          oneOf:
          - $ref: '#/components/schemas/FreeStartSpec'
            description: |-
              A start in free flight from a given state instead of the rail (an air start, a stage
              after separation, a flight resumed from a row of another): the rail is then not flown.
          - type: 'null'
        friction:
          description: Coulomb friction coefficient.
          format: double
          type: number
        heading_deg:
          description: Heading, degrees clockwise from north.
          format: double
          type: number
        inclination_deg:
          description: Inclination above the horizon, degrees (90 is vertical).
          format: double
          type: number
        rail_length_m:
          description: Rail length, m.
          format: double
          type: number
      required:
      - rail_length_m
      - inclination_deg
      type: object
    LimitsAggregate:
      description: A sweep against the site's limits.
      properties:
        above_ceiling:
          oneOf:
          - $ref: '#/components/schemas/Fraction'
            description: Runs whose apogee went above the ceiling.
          - type: 'null'
        ceiling_agl_m:
          description: The ceiling as a height above the pad, m.
          format: double
          type:
          - number
          - 'null'
        keep_out:
          description: Runs that landed inside each keep-out area.
          items:
            $ref: '#/components/schemas/KeepOutFraction'
          type: array
        outside_waiver:
          oneOf:
          - $ref: '#/components/schemas/Fraction'
            description: Runs that landed outside the waiver.
          - type: 'null'
      required:
      - keep_out
      type: object
    LimitsSpec:
      additionalProperties: false
      description: A site's limits, each optional.
      properties:
        ceiling:
          oneOf:
          - $ref: '#/components/schemas/CeilingSpec'
            description: How high it may go.
          - type: 'null'
        keep_out:
          description: Where it must not land.
          items:
            $ref: '#/components/schemas/KeepOutSpec'
          type: array
        waiver:
          oneOf:
          - $ref: '#/components/schemas/WaiverSpec'
            description: Where the rocket may land.
          - type: 'null'
      type: object
    MassOverrideSpec:
      additionalProperties: false
      description: Declared mass properties (RocketPy's `Rocket(mass, inertia, center_of_mass_without_motor)`).
      properties:
        cg_station_m:
          description: Centre of mass, m aft of the nose tip.
          format: double
          type: number
        inertia_kg_m2:
          description: |-
            Inertia about that centre: [I_11, I_22, I_33] (transverse, transverse, axial) or the six
            [I_11, I_22, I_33, I_12, I_13, I_23], kg·m².
          items:
            format: double
            type: number
          type: array
        mass_kg:
          description: Mass without motors, kg.
          format: double
          type: number
      required:
      - mass_kg
      - cg_station_m
      - inertia_kg_m2
      type: object
    MotorSpec:
      additionalProperties: false
      description: A motor at its station.
      properties:
        diameter_m:
          description: 'Motor diameter, m (default: the `.eng` file''s).'
          format: double
          type:
          - number
          - 'null'
        dry_cg_m:
          description: 'Centre of dry mass, m forward of the nozzle exit (default: half the motor''s length).'
          format: double
          type:
          - number
          - 'null'
        dry_inertia_kg_m2:
          description: |-
            Dry inertia about the centre of dry mass: [transverse, axial], kg·m² (default: a solid
            cylinder of the motor's size).
          items:
            format: double
            type: number
          type:
          - array
          - 'null'
        dry_mass_kg:
          description: 'Dry mass, kg (default: the `.eng` file''s total less propellant).'
          format: double
          type:
          - number
          - 'null'
        grains:
          oneOf:
          - $ref: '#/components/schemas/GrainsSpec'
            description: |-
              RocketPy `SolidMotor` grains; without them (and without a table) the propellant is a
              lumped cylinder.
          - type: 'null'
        ignition_s:
          description: Ignition time, s.
          format: double
          type: number
        length_m:
          description: 'Motor length, m (default: the `.eng` file''s).'
          format: double
          type:
          - number
          - 'null'
        nozzle_exit_radius_m:
          description: Nozzle exit radius, m.
          format: double
          type: number
        nozzle_station_m:
          description: Station of the nozzle exit, m aft of the nose tip.
          format: double
          type: number
        propellant_cg_m:
          description: Propellant centre, m forward of the nozzle exit (lumped propellant; default mid-length).
          format: double
          type:
          - number
          - 'null'
        propellant_mass_kg:
          description: 'Propellant mass, kg (default: the `.eng` file''s).'
          format: double
          type:
          - number
          - 'null'
        propellant_table:
          oneOf:
          - $ref: '#/components/schemas/PropellantTableSpec'
            description: |-
              The propellant's mass, centre and inertia against time (a hybrid or liquid motor, whose
              propellant does not burn away in proportion to the impulse); instead of
              `propellant_mass_kg`, `propellant_cg_m` and `grains`.
          - type: 'null'
        reference_pressure_pa:
          description: The pressure the curve was measured at, Pa (thrust is corrected to ambient pressure).
          format: double
          type:
          - number
          - 'null'
        thrust:
          $ref: '#/components/schemas/ThrustSpec'
          description: The thrust curve.
        thrust_factor:
          description: |-
            A multiplier on the thrust at every point of the curve, after `total_impulse_ns`
            (default 1): the impulse scales with it, thrust-scaled as above. A sweep disperses a real
            curve's impulse coherently by dispersing this one factor.
          format: double
          type: number
        total_impulse_ns:
          description: |-
            Scales the curve's thrust so that its total impulse is this, N·s (default: the curve's
            own). Thrust-scaled: the burn time and the propellant stay, so the effective exhaust
            velocity changes with it.
          format: double
          type:
          - number
          - 'null'
      required:
      - nozzle_station_m
      - thrust
      type: object
    NormalForceSpec:
      description: Normal-force models.
      oneOf:
      - description: |-
          Computed per component: Barrowman with compressibility below Mach 0.9, a transonic
          blend, supersonic strip theory to Mach 5, body lift (docs/aerodynamics.md).
        enum:
        - computed
        type: string
      - description: |-
          RocketPy 1.13.0's conventions: Barrowman's components with Diederich's fin correlation
          and RocketPy's β, no body lift (for comparisons with RocketPy; `barrowman` is an alias).
        enum:
        - rocketpy
        type: string
      - description: 'None: drag only.'
        enum:
        - none
        type: string
      - description: |-
          A declared table of C_N and the centre of pressure against Mach and α (as RASAero II
          exports), replacing the computed normal force.
        properties:
          table:
            $ref: '#/components/schemas/NormalForceTableSpec'
            description: |-
              A declared table of C_N and the centre of pressure against Mach and α (as RASAero II
              exports), replacing the computed normal force.
        required:
        - table
        type: object
    NormalForceTableSpec:
      additionalProperties: false
      description: |-
        C_N and the centre of pressure on a Mach × α grid, bilinear between the points and held
        beyond the ends.
      properties:
        alpha_deg:
          description: Angles of attack, degrees, increasing from 0.
          items:
            format: double
            type: number
          type: array
        cn:
          description: 'C_N on the reference area: one row per Mach number, one value per angle.'
          items:
            items:
              format: double
              type: number
            type: array
          type: array
        cp_station_m:
          description: 'Centre of pressure, m aft of the nose tip: one row per Mach number, one value per angle.'
          items:
            items:
              format: double
              type: number
            type: array
          type: array
        mach:
          description: Mach numbers, increasing, ≥ 0.
          items:
            format: double
            type: number
          type: array
      required:
      - mach
      - alpha_deg
      - cn
      - cp_station_m
      type: object
    NormalSpec:
      additionalProperties: false
      description: |-
        A normal distribution, truncated to [min, max] when either is given (drawn by inverting
        the truncated CDF, so that no impossible value is ever drawn and no draw is thrown away).
      properties:
        max:
          description: The largest draw (default none).
          format: double
          type:
          - number
          - 'null'
        mean:
          description: Mean (default 0).
          format: double
          type: number
        min:
          description: The smallest draw (default none).
          format: double
          type:
          - number
          - 'null'
        std:
          description: Standard deviation, >= 0.
          format: double
          type: number
      required:
      - std
      type: object
    NoseConeSpec:
      additionalProperties: false
      description: A nose cone, its tip at `station_m`.
      properties:
        base_radius_m:
          description: Base radius, m.
          format: double
          type: number
        cd_override:
          description: A drag coefficient on the reference area replacing this part's computed drag.
          format: double
          type:
          - number
          - 'null'
        finish:
          $ref: '#/components/schemas/FinishSpec'
          description: Surface finish (default regular paint, 60 µm).
        kind:
          enum:
          - nose_cone
          type: string
        length_m:
          description: Length, m.
          format: double
          type: number
        mass:
          $ref: '#/components/schemas/PartMassSpec'
          description: Mass.
        shape:
          $ref: '#/components/schemas/NoseShapeSpec'
          description: Profile.
        station_m:
          description: Station of the tip, m.
          format: double
          type: number
      required:
      - kind
      - shape
      - length_m
      - base_radius_m
      type: object
    NoseShapeSpec:
      description: Nose-cone and transition profiles.
      oneOf:
      - description: Straight cone.
        enum:
        - conical
        type: string
      - description: Tangent ogive.
        enum:
        - ogive
        type: string
      - description: Von Kármán (Haack, C = 0).
        enum:
        - von_karman
        type: string
      - description: LV-Haack (C = 1/3).
        enum:
        - lv_haack
        type: string
      - description: Parabolic series with K = 0.5 ("parabolic").
        enum:
        - parabolic
        type: string
      - description: Power series with n = 0.5.
        enum:
        - power_half
        type: string
      - description: Elliptical.
        enum:
        - elliptical
        type: string
      - description: Haack series with parameter C (0 von Kármán, 1/3 LV-Haack).
        properties:
          haack:
            description: Haack series with parameter C (0 von Kármán, 1/3 LV-Haack).
            properties:
              c:
                description: C.
                format: double
                type: number
            required:
            - c
            type: object
        required:
        - haack
        type: object
      - description: Parabolic series with parameter K (0 cone, 0.5 half, 0.75 three-quarter, 1 full).
        properties:
          parabolic_series:
            description: Parabolic series with parameter K (0 cone, 0.5 half, 0.75 three-quarter, 1 full).
            properties:
              k:
                description: K.
                format: double
                type: number
            required:
            - k
            type: object
        required:
        - parabolic_series
        type: object
      - description: Power series r = R (x/L)^n, 0 < n ≤ 1.
        properties:
          power_series:
            description: Power series r = R (x/L)^n, 0 < n ≤ 1.
            properties:
              n:
                description: n.
                format: double
                type: number
            required:
            - n
            type: object
        required:
        - power_series
        type: object
      - description: |-
          OpenRocket's ogive with parameter κ in [0, 1]: 1 the tangent ogive, smaller values
          secant ogives, 0 a cone.
        properties:
          ogive_series:
            description: |-
              OpenRocket's ogive with parameter κ in [0, 1]: 1 the tangent ogive, smaller values
              secant ogives, 0 a cone.
            properties:
              k:
                description: κ.
                format: double
                type: number
            required:
            - k
            type: object
        required:
        - ogive_series
        type: object
    OffsetsSpec:
      additionalProperties: false
      description: |-
        Where the aerodynamic force and the thrust act off the rocket's axis, as [x, y] in body axes,
        m (ADR 0042): each adds the moment e × F. Body axes at launch: z along the rail, x horizontal
        to the right of the rail's heading, y completing them (toward the rail's lower side); they
        turn with the rocket. RocketPy's `add_cm_eccentricity(x, y)` is both at [−x, −y] in its body
        axes.
      properties:
        aero_m:
          description: The aerodynamic force's line (centre of pressure and drag) from the axis, m (default 0).
          items:
            format: double
            type: number
          type: array
        thrust_m:
          description: The thrust's line from the axis, every motor's, m (default 0).
          items:
            format: double
            type: number
          type: array
      type: object
    ParachuteSpec:
      additionalProperties: false
      description: A parachute.
      properties:
        added_air_m3:
          description: |-
            The air the open canopy carries along, m³ (default 0): its added mass ρ V_a slows the
            descent's response to a change of speed, not its steady speed. For a canopy of radius R
            and height H, RocketPy 1.13.0 takes V_a = k_a (2/3)π R² H, with
            k_a = 1.068 (1 − 1.465 p − 0.25975 p² + 1.2626 p³) for porosity p (ADR 0010 amendment).
          format: double
          type: number
        cd_s_m2:
          description: C_D·S, m².
          format: double
          type: number
        lag_s:
          description: Trigger to open, s.
          format: double
          type: number
        name:
          description: Name.
          type: string
        trigger:
          $ref: '#/components/schemas/TriggerSpec'
          description: What opens it.
      required:
      - name
      - cd_s_m2
      - trigger
      type: object
    PartMassSpec:
      description: How a part's mass is given.
      oneOf:
      - description: A weighed mass, optionally with its centre from the part's forward end.
        properties:
          cg_from_fore_m:
            description: m aft of the part's forward end.
            format: double
            type:
            - number
            - 'null'
          mass_kg:
            description: kg.
            format: double
            type: number
        required:
        - mass_kg
        type: object
      - description: A material.
        properties:
          density_kg_m3:
            description: kg/m³.
            format: double
            type: number
          wall_thickness_m:
            description: m; solid when absent.
            format: double
            type:
            - number
            - 'null'
        required:
        - density_kg_m3
        type: object
    Perturbation:
      additionalProperties: false
      description: 'One perturbation: exactly one of `normal`, `uniform`, `triangular`, `choices`, and a scale.'
      properties:
        choices:
          description: One of these values, each equally likely.
          items:
            format: double
            type: number
          type:
          - array
          - 'null'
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
      type: object
    Phase:
      description: The phase of the flight.
      enum:
      - pad
      - rail
      - free
      - descent
      type: string
    PointMassSpec:
      additionalProperties: false
      description: A point mass on the axis.
      properties:
        kind:
          enum:
          - point_mass
          type: string
        mass_kg:
          description: Mass, kg.
          format: double
          type: number
        station_m:
          description: Station, m.
          format: double
          type: number
      required:
      - kind
      - station_m
      - mass_kg
      type: object
    ProgressLine:
      description: A progress line.
      properties:
        done:
          description: Runs done.
          format: int64
          minimum: 0
          type: integer
        failed:
          description: Runs failed so far.
          format: int64
          minimum: 0
          type: integer
        total:
          description: Runs in the sweep.
          format: int64
          minimum: 0
          type: integer
        type:
          description: Always `progress`.
          type: string
      required:
      - type
      - done
      - total
      - failed
      type: object
    PropellantTableSpec:
      additionalProperties: false
      description: |-
        A propellant tabulated against time from ignition: mass (cubic Hermite on the mass flow
        where it is given, linear otherwise), centre and inertia (linear), the first row held before
        its time and the last after. Every time is a stop of the flight.
      properties:
        cg_m:
          description: Centre of the propellant's mass at each time, m forward of the nozzle exit.
          items:
            format: double
            type: number
          type: array
        inertia_kg_m2:
          description: |-
            Its [transverse, axial] inertia about its own centre at each time, kg·m² (default: a
            solid cylinder of the motor's `length_m` and `diameter_m`, which must then be given).
          items:
            items:
              format: double
              type: number
            type: array
          type:
          - array
          - 'null'
        mass_flow_kg_s:
          description: |-
            Its mass flow at each time, kg/s (≤ 0): the mass is then the cubic Hermite through the
            masses with these slopes, which must keep it falling between samples.
          items:
            format: double
            type: number
          type:
          - array
          - 'null'
        mass_kg:
          description: Propellant mass at each time, kg, never increasing.
          items:
            format: double
            type: number
          type: array
        t_s:
          description: Times from ignition, s, increasing; the last at or before burnout.
          items:
            format: double
            type: number
          type: array
      required:
      - t_s
      - mass_kg
      - cg_m
      type: object
    RailButtonSpec:
      additionalProperties: false
      description: |-
        A rail button. Its drag needs its height; without one it is OpenRocket's default 1010
        button scaled to the outer diameter (height = outer diameter, notch 0.82 of it, base and
        flange 0.21 of the height each).
      properties:
        base_height_m:
          description: Height of the standoff below the notch, m (default 0.21 of the height).
          format: double
          type:
          - number
          - 'null'
        cd_override:
          description: A drag coefficient on the reference area replacing this part's computed drag.
          format: double
          type:
          - number
          - 'null'
        finish:
          $ref: '#/components/schemas/FinishSpec'
          description: Surface finish (default regular paint, 60 µm).
        flange_height_m:
          description: Height of the flange above the notch, m (default 0.21 of the height).
          format: double
          type:
          - number
          - 'null'
        height_m:
          description: Height above the body, m (default the outer diameter).
          format: double
          type:
          - number
          - 'null'
        inner_diameter_m:
          description: Diameter of the notch, m (default 0.82 of the outer).
          format: double
          type:
          - number
          - 'null'
        kind:
          enum:
          - rail_button
          type: string
        mass_kg:
          description: Mass, kg.
          format: double
          type: number
        outer_diameter_m:
          description: Outer diameter, m.
          format: double
          type: number
        station_m:
          description: Station of its forward edge, m.
          format: double
          type: number
      required:
      - kind
      - station_m
      - outer_diameter_m
      type: object
    RocketSpec:
      additionalProperties: false
      description: The airframe.
      properties:
        aerodynamics:
          $ref: '#/components/schemas/AeroSpec'
          description: 'The aerodynamic model (default: everything computed from the components).'
        components:
          description: Components, ordered from the nose tip.
          items:
            $ref: '#/components/schemas/ComponentSpec'
          type: array
        mass_override:
          oneOf:
          - $ref: '#/components/schemas/MassOverrideSpec'
            description: Declared dry mass properties of everything but the motors, replacing the computed ones.
          - type: 'null'
        offsets:
          oneOf:
          - $ref: '#/components/schemas/OffsetsSpec'
            description: 'Lines of action off the axis, for a rocket built off true (default: none).'
          - type: 'null'
        reference_diameter_m:
          description: 'Reference diameter, m (default: the largest body diameter).'
          format: double
          type:
          - number
          - 'null'
      required:
      - components
      type: object
    Row:
      description: |-
        Position, velocity, attitude and loads at one instant (a row, or an event's sample): SI,
        the centre of mass from the pad in the launch frame (east, north, up).
      properties:
        accel_m_s2:
          description: |-
            Acceleration of the centre of dry mass, m/s² (kinematic: gravity's pull included, as
            the summary's `max_accel_m_s2`).
          format: double
          type: number
        aero_force_body_n:
          description: Aerodynamic force in body axes, N.
          items:
            format: double
            type: number
          type: array
        alpha_deg:
          description: Total angle of attack, degrees.
          format: double
          type: number
        cg_station_m:
          description: Centre of mass station, m aft of the nose tip.
          format: double
          type: number
        east_m:
          description: Centre of mass east of the pad, m.
          format: double
          type: number
        height_agl_m:
          description: Height above the pad's ellipsoidal height, m.
          format: double
          type: number
        latitude_deg:
          description: Geodetic latitude (WGS84), degrees.
          format: double
          type: number
        longitude_deg:
          description: Longitude (WGS84), degrees east.
          format: double
          type: number
        mach:
          description: Mach number.
          format: double
          type: number
        mass_kg:
          description: Mass, kg.
          format: double
          type: number
        north_m:
          description: North of the pad, m.
          format: double
          type: number
        omega_rad_s:
          description: Body rates, rad/s.
          items:
            format: double
            type: number
          type: array
        phase:
          $ref: '#/components/schemas/Phase'
          description: The phase.
        q_pa:
          description: Dynamic pressure, Pa.
          format: double
          type: number
        q_wxyz:
          description: Attitude quaternion body → launch frame (w, x, y, z).
          items:
            format: double
            type: number
          type: array
        speed_m_s:
          description: Speed, m/s.
          format: double
          type: number
        t_s:
          description: Time, s.
          format: double
          type: number
        thrust_n:
          description: Thrust, N.
          format: double
          type: number
        up_m:
          description: Up from the pad (launch frame), m.
          format: double
          type: number
        v_east_m_s:
          description: Velocity east, m/s.
          format: double
          type: number
        v_north_m_s:
          description: Velocity north, m/s.
          format: double
          type: number
        v_up_m_s:
          description: Velocity up, m/s.
          format: double
          type: number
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
      type: object
    RunFailure:
      description: Why a run failed.
      properties:
        cause:
          description: A short name of the cause, the key of the aggregate's `failed.by_cause`.
          type: string
        message:
          description: What went wrong.
          type: string
      required:
      - cause
      - message
      type: object
    RunSchema:
      description: One run of a sweep.
      properties:
        error:
          oneOf:
          - $ref: '#/components/schemas/RunFailure'
            description: Why it failed, when it did.
          - type: 'null'
        index:
          description: Run index, from 0.
          format: int64
          minimum: 0
          type: integer
        limits:
          oneOf:
          - $ref: '#/components/schemas/Verdict'
            description: The run against the site's limits, when the request gives them.
          - type: 'null'
        sampled:
          additionalProperties:
            format: double
            type: number
          description: Dispersion key → the value this run used (for `wind.*`, the draw as applied).
          propertyNames:
            type: string
          type: object
        summary:
          oneOf:
          - $ref: '#/components/schemas/Summary'
            description: The run's summary, when it flew.
          - type: 'null'
      required:
      - index
      - sampled
      type: object
    Scale:
      description: How a draw `d` changes a field's value `x`.
      enum:
      - absolute
      - relative
      - value
      type: string
    SettingsSpec:
      additionalProperties: false
      description: Integration settings and limits.
      properties:
        integrator:
          $ref: '#/components/schemas/IntegratorSpec'
          description: '`dormand_prince` (default) or `rk4`.'
        max_steps:
          description: Step limit.
          format: int64
          minimum: 0
          type: integer
        rk4_step_s:
          description: RK4 step, s.
          format: double
          type: number
        stop_at:
          $ref: '#/components/schemas/StopAtSpec'
          description: 'Where the flight ends: `ground` (default) or `apogee` (its summary then has no landing).'
        time_cap_s:
          description: Time cap, s.
          format: double
          type: number
        tolerance:
          description: |-
            Relative and absolute tolerance (Dormand–Prince). When it is not given: 1e-8 for a
            flight (`FLIGHT_TOLERANCE`, the spec's), 1e-6 for each run of a sweep
            (`SWEEP_TOLERANCE`; decision 0014).
          format: double
          type:
          - number
          - 'null'
      type: object
    StabilityLine:
      description: |-
        The stability report (`hpr_engine::stability`): the centre of mass at liftoff and burnout,
        the centre of pressure and static margin against Mach, the liftoff mass and thrust-to-weight.
      properties:
        cg_burnout_station_m:
          description: Centre of mass after the last burnout, m aft of the nose tip.
          format: double
          type: number
        cg_liftoff_station_m:
          description: Centre of mass at liftoff, m aft of the nose tip.
          format: double
          type: number
        cp_station_m:
          description: The centre of pressure at each, m aft of the nose tip (null without a normal force).
          items:
            format: double
            type:
            - number
            - 'null'
          type: array
        liftoff_mass_kg:
          description: Mass at liftoff, kg.
          format: double
          type: number
        mach:
          description: The Mach numbers of the lists below.
          items:
            format: double
            type: number
          type: array
        static_margin_burnout_cal:
          description: The static margin after burnout at each, calibres.
          items:
            format: double
            type:
            - number
            - 'null'
          type: array
        static_margin_liftoff_cal:
          description: The static margin at liftoff at each, calibres.
          items:
            format: double
            type:
            - number
            - 'null'
          type: array
        thrust_to_weight:
          description: 'The motors lit at the start: average thrust over the liftoff weight (null without one).'
          format: double
          type:
          - number
          - 'null'
      required:
      - liftoff_mass_kg
      - cg_liftoff_station_m
      - cg_burnout_station_m
      - mach
      - cp_station_m
      - static_margin_liftoff_cal
      - static_margin_burnout_cal
      type: object
    StartPointSpec:
      description: The body point of a free start's position and velocity.
      enum:
      - centre_of_mass
      - centre_of_dry_mass
      - nose_tip
      type: string
    Stats:
      description: Statistics of one quantity over the runs that have it.
      properties:
        count:
          description: Runs with a value.
          format: int64
          minimum: 0
          type: integer
        max:
          description: Largest.
          format: double
          type:
          - number
          - 'null'
        mean:
          description: Mean.
          format: double
          type:
          - number
          - 'null'
        min:
          description: Smallest.
          format: double
          type:
          - number
          - 'null'
        percentiles:
          description: Percentiles p1, p5, p10, p25, p50, p75, p90, p95, p99 (Hyndman and Fan 1996, type 7).
          type: object
        std:
          description: Sample standard deviation (n − 1).
          format: double
          type:
          - number
          - 'null'
      required:
      - count
      - percentiles
      type: object
    StopAtSpec:
      description: Where a flight ends.
      enum:
      - ground
      - apogee
      type: string
    Summary:
      description: |-
        A flight's whole-flight numbers (the last line of `POST /flights`, each sweep run's
        summary, `hpr fly --format summary`). Speeds and accelerations are of the centre of dry
        mass; heights of the centre of mass above the pad's ellipsoidal height.
      properties:
        apogee_agl_m:
          description: Apogee of the centre of mass above the pad, m.
          format: double
          type:
          - number
          - 'null'
        apogee_east_m:
          description: East of the pad at apogee, m.
          format: double
          type:
          - number
          - 'null'
        apogee_latitude_deg:
          description: Latitude of the centre of mass at apogee (WGS84), degrees.
          format: double
          type:
          - number
          - 'null'
        apogee_longitude_deg:
          description: Longitude at apogee, degrees east.
          format: double
          type:
          - number
          - 'null'
        apogee_north_m:
          description: North of the pad at apogee, m.
          format: double
          type:
          - number
          - 'null'
        apogee_time_s:
          description: Time of apogee, s.
          format: double
          type:
          - number
          - 'null'
        burnout_time_s:
          description: Last burnout, s.
          format: double
          type:
          - number
          - 'null'
        cg_burnout_station_m:
          description: Centre of mass after the last burnout, m aft of the nose tip.
          format: double
          type:
          - number
          - 'null'
        cg_liftoff_station_m:
          description: Centre of mass at liftoff, m aft of the nose tip.
          format: double
          type:
          - number
          - 'null'
        cp_station_m:
          description: The centre of pressure at each of them, m aft of the nose tip.
          items:
            format: double
            type:
            - number
            - 'null'
          type: array
        descent_rate_m_s:
          description: |-
            Per parachute, in the flight's order: the rate the height falls at the end of the
            stage it was the last to open (at the next opening or at ground contact), m/s; null
            if it never opened, or opened together with the next.
          items:
            format: double
            type:
            - number
            - 'null'
          type: array
        evaluations:
          description: Derivative evaluations.
          format: int64
          minimum: 0
          type: integer
        impact_speed_m_s:
          description: Speed at ground contact, m/s.
          format: double
          type:
          - number
          - 'null'
        impact_time_s:
          description: Time of ground contact, s.
          format: double
          type:
          - number
          - 'null'
        impact_vertical_speed_m_s:
          description: |-
            The vertical part of the impact: the rate at which the centre of mass's height falls
            at ground contact, m/s (positive down).
          format: double
          type:
          - number
          - 'null'
        landing_east_m:
          description: East of the pad at landing, m.
          format: double
          type:
          - number
          - 'null'
        landing_latitude_deg:
          description: Latitude of the centre of mass at ground contact (WGS84), degrees.
          format: double
          type:
          - number
          - 'null'
        landing_longitude_deg:
          description: Longitude at ground contact, degrees east.
          format: double
          type:
          - number
          - 'null'
        landing_north_m:
          description: North of the pad at landing, m.
          format: double
          type:
          - number
          - 'null'
        liftoff_mass_kg:
          description: 'The stability report (docs/aerodynamics.md): mass at liftoff, kg.'
          format: double
          type:
          - number
          - 'null'
        max_accel_m_s2:
          description: Largest acceleration, m/s².
          format: double
          type: number
        max_accel_powered_m_s2:
          description: Largest acceleration while a motor burns, m/s².
          format: double
          type: number
        max_mach:
          description: Largest Mach number.
          format: double
          type: number
        max_speed_m_s:
          description: Largest speed, m/s.
          format: double
          type: number
        rail_exit_speed_m_s:
          description: Speed at rail exit, m/s.
          format: double
          type:
          - number
          - 'null'
        rail_exit_time_s:
          description: Rail exit time, s.
          format: double
          type:
          - number
          - 'null'
        stability_mach:
          description: The Mach numbers the next three lists are given at.
          items:
            format: double
            type:
            - number
            - 'null'
          type: array
        static_margin_burnout_cal:
          description: The static margin after burnout at each of them, calibres.
          items:
            format: double
            type:
            - number
            - 'null'
          type: array
        static_margin_cal:
          description: Static margin at liftoff, calibres.
          format: double
          type:
          - number
          - 'null'
        static_margin_liftoff_cal:
          description: The static margin at liftoff at each of them, calibres.
          items:
            format: double
            type:
            - number
            - 'null'
          type: array
        steps:
          description: Accepted steps.
          format: int64
          minimum: 0
          type: integer
        termination:
          $ref: '#/components/schemas/Termination'
          description: How it ended.
        thrust_to_weight:
          description: The average thrust of the motors lit at the start over the liftoff weight.
          format: double
          type:
          - number
          - 'null'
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
      type: object
    SweepOutput:
      additionalProperties: false
      description: What a sweep's stream carries.
      properties:
        format:
          $ref: '#/components/schemas/Format'
          description: How the sweep is written (default `ndjson`).
        progress_every:
          description: A progress line after every this many runs (and after the last). Default 100.
          format: int64
          minimum: 1
          type: integer
        units:
          $ref: '#/components/schemas/Units'
          description: Units of the `svg` picture (`si` or `imperial`); numbers on the wire stay SI.
      type: object
    SweepRequest:
      additionalProperties: false
      description: Body of `POST /sweeps` and the file `hpr sweep` reads.
      oneOf:
      - not:
          required:
          - example
        required:
        - flight
      - not:
          required:
          - flight
        required:
        - example
      properties:
        dispersion:
          additionalProperties:
            $ref: '#/components/schemas/Perturbation'
          description: |-
            What to perturb: a JSON Pointer into the flight (`/rocket/components/4/mass_kg`), or
            `launch.inclination_deg`, `launch.heading_deg`, `wind.east_m_s`, `wind.north_m_s` (the
            wind ones apply to the wind at every height, constant or table).
          propertyNames:
            type: string
          type: object
        example:
          description: The name of an embedded example.
          type:
          - string
          - 'null'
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
          description: Values to set in the flight before the sweep, by JSON Pointer.
          type: object
        runs:
          description: 'How many runs: 1 to the server''s HPR_MAX_RUNS (100,000 by default).'
          format: int64
          maximum: 100000
          minimum: 1
          type: integer
        seed:
          description: 'The seed: with the run index, it fixes each run''s draws.'
          format: int64
          minimum: 0
          type: integer
      required:
      - runs
      - seed
      type: object
    SweepStreamLine:
      description: One line of a sweep's stream, told by its `type`.
      oneOf:
      - allOf:
        - $ref: '#/components/schemas/RunSchema'
          description: A run.
        - properties:
            type:
              enum:
              - run
              type: string
          required:
          - type
          type: object
        description: A run.
      - allOf:
        - $ref: '#/components/schemas/ProgressLine'
          description: Progress.
        - properties:
            type:
              enum:
              - progress
              type: string
          required:
          - type
          type: object
        description: Progress.
      - allOf:
        - $ref: '#/components/schemas/AggregateLine'
          description: The last line of a sweep that ran.
        - properties:
            type:
              enum:
              - aggregate
              type: string
          required:
          - type
          type: object
        description: The last line of a sweep that ran.
      - allOf:
        - $ref: '#/components/schemas/ErrorLineSchema'
          description: The last line of a stream that failed.
        - properties:
            type:
              enum:
              - error
              type: string
          required:
          - type
          type: object
        description: The last line of a stream that failed.
    Termination:
      description: How a flight ended.
      enum:
      - ground_hit
      - no_liftoff
      - stalled_on_rail
      - time_cap
      - step_limit
      - apogee
      type: string
    ThrustSpec:
      description: A thrust curve.
      oneOf:
      - description: Inline [[t, F], …] points, s and N.
        properties:
          points:
            description: Inline [[t, F], …] points, s and N.
            items:
              items:
                format: double
                type: number
              type: array
            type: array
        required:
        - points
        type: object
      - description: The text of a RASP `.eng` file, and which motor of it (default the first).
        properties:
          eng:
            description: The text of a RASP `.eng` file, and which motor of it (default the first).
            properties:
              designation:
                description: Designation to pick.
                type:
                - string
                - 'null'
              text:
                description: File text.
                type: string
            required:
            - text
            type: object
        required:
        - eng
        type: object
      - description: 'Two-column CSV text: time (s), thrust (N); a non-numeric first line is a header.'
        properties:
          csv:
            description: 'Two-column CSV text: time (s), thrust (N); a non-numeric first line is a header.'
            type: string
        required:
        - csv
        type: object
      - description: |-
          hpr's own parametric curve: a 5% rise, a linear burn from `start` to `end` of the
          average thrust, and a 5% tail-off, scaled to the total impulse.
        properties:
          parametric:
            description: |-
              hpr's own parametric curve: a 5% rise, a linear burn from `start` to `end` of the
              average thrust, and a 5% tail-off, scaled to the total impulse.
            properties:
              burn_time_s:
                description: Burn time, s.
                format: double
                type: number
              start_over_average:
                description: Thrust at the start of the burn over the average (1 neutral, >1 regressive).
                format: double
                type: number
              total_impulse_ns:
                description: Total impulse, N·s.
                format: double
                type: number
            required:
            - total_impulse_ns
            - burn_time_s
            type: object
        required:
        - parametric
        type: object
    TransitionSpec:
      additionalProperties: false
      description: |-
        A transition (shoulder or boattail): a nose profile of base |r_aft − r_fore| standing on the
        smaller radius, tip at the smaller end; conical by default.
      properties:
        aft_radius_m:
          description: Aft radius, m.
          format: double
          type: number
        cd_override:
          description: A drag coefficient on the reference area replacing this part's computed drag.
          format: double
          type:
          - number
          - 'null'
        finish:
          $ref: '#/components/schemas/FinishSpec'
          description: Surface finish (default regular paint, 60 µm).
        fore_radius_m:
          description: Forward radius, m.
          format: double
          type: number
        kind:
          enum:
          - transition
          type: string
        length_m:
          description: Length, m.
          format: double
          type: number
        mass:
          $ref: '#/components/schemas/PartMassSpec'
          description: Mass.
        shape:
          $ref: '#/components/schemas/NoseShapeSpec'
          description: Profile (default conical).
        station_m:
          description: Station of the forward end, m.
          format: double
          type: number
      required:
      - kind
      - station_m
      - length_m
      - fore_radius_m
      - aft_radius_m
      type: object
    TriangularSpec:
      additionalProperties: false
      description: A triangular distribution.
      properties:
        high:
          description: Upper bound.
          format: double
          type: number
        low:
          description: Lower bound.
          format: double
          type: number
        mode:
          description: Most likely value, within [low, high].
          format: double
          type: number
      required:
      - low
      - mode
      - high
      type: object
    TriggerSpec:
      description: Parachute triggers.
      oneOf:
      - description: At apogee.
        enum:
        - apogee
        type: string
      - description: Coming down through this height above the pad, m.
        properties:
          height_m:
            description: Coming down through this height above the pad, m.
            format: double
            type: number
        required:
        - height_m
        type: object
      - description: At this flight time, s.
        properties:
          time_s:
            description: At this flight time, s.
            format: double
            type: number
        required:
        - time_s
        type: object
      - description: |-
          At a delay after the first event of a kind: `liftoff`, `rail_exit`, `burnout`,
          `apogee` or `parachute_open`.
        properties:
          after_event:
            description: |-
              At a delay after the first event of a kind: `liftoff`, `rail_exit`, `burnout`,
              `apogee` or `parachute_open`.
            properties:
              delay_s:
                description: Delay, s.
                format: double
                type: number
              event:
                description: The event's name.
                type: string
            required:
            - event
            - delay_s
            type: object
        required:
        - after_event
        type: object
      - description: |-
          When every condition given holds, in free flight or under another canopy: the vertical
          speed below a value, the height above the pad above another, the static pressure above
          or below others (any may be left out, not all). It fires when the last of them comes to
          hold, on the way up as well as down (a flight computer's "slow and high enough" rule, or
          a barometric deployment: descending and the pressure above the value at a height).
        properties:
          conditions:
            description: |-
              When every condition given holds, in free flight or under another canopy: the vertical
              speed below a value, the height above the pad above another, the static pressure above
              or below others (any may be left out, not all). It fires when the last of them comes to
              hold, on the way up as well as down (a flight computer's "slow and high enough" rule, or
              a barometric deployment: descending and the pressure above the value at a height).
            properties:
              height_above_m:
                description: Fires only while the height above the pad is above this, m.
                format: double
                type:
                - number
                - 'null'
              pressure_above_pa:
                description: |-
                  Fires only while the static pressure at the centre of mass (the flight's atmosphere at
                  its height) is above this, Pa: a barometric altimeter's "below a height".
                format: double
                type:
                - number
                - 'null'
              pressure_below_pa:
                description: Fires only while that pressure is below this, Pa.
                format: double
                type:
                - number
                - 'null'
              vertical_speed_below_m_s:
                description: Fires only while the vertical speed is below this, m/s (positive up).
                format: double
                type:
                - number
                - 'null'
            type: object
        required:
        - conditions
        type: object
      - description: After another parachute (by index) opens.
        properties:
          after_parachute:
            description: After another parachute (by index) opens.
            properties:
              delay_s:
                description: Delay, s.
                format: double
                type: number
              index:
                description: Index in `parachutes`.
                minimum: 0
                type: integer
            required:
            - index
            - delay_s
            type: object
        required:
        - after_parachute
        type: object
    TubeFinSetSpec:
      additionalProperties: false
      description: 'A set of tube fins: short tubes along the body, touching it, spaced evenly round it.'
      properties:
        body_radius_m:
          description: Body radius where they sit, m.
          format: double
          type: number
        cd_override:
          description: A drag coefficient on the reference area replacing this set's computed drag.
          format: double
          type:
          - number
          - 'null'
        count:
          description: Number of tubes, 1 to 64.
          format: int32
          maximum: 64
          minimum: 1
          type: integer
        finish:
          $ref: '#/components/schemas/FinishSpec'
          description: Surface finish (default regular paint, 60 µm).
        inner_radius_m:
          description: Inner radius of each tube, m.
          format: double
          type: number
        kind:
          enum:
          - tube_fin_set
          type: string
        length_m:
          description: Length of each tube, m.
          format: double
          type: number
        mass:
          $ref: '#/components/schemas/PartMassSpec'
          description: Mass of the whole set.
        outer_radius_m:
          description: Outer radius of each tube, m.
          format: double
          type: number
        roll_deg:
          description: Roll position of the first tube, degrees from x_B toward y_B (default 0).
          format: double
          type: number
        station_m:
          description: Station of the tubes' forward ends, m.
          format: double
          type: number
      required:
      - kind
      - station_m
      - count
      - length_m
      - outer_radius_m
      - inner_radius_m
      - body_radius_m
      type: object
    UniformSpec:
      additionalProperties: false
      description: A uniform distribution on [low, high].
      properties:
        high:
          description: Upper bound, >= low.
          format: double
          type: number
        low:
          description: Lower bound.
          format: double
          type: number
      required:
      - low
      - high
      type: object
    Units:
      description: |-
        The units numbers are shown in to people: SI on the wire always; the CLI's summary and the
        SVG plots may show feet (US waivers are in feet).
      enum:
      - si
      - imperial
      type: string
    Verdict:
      description: |-
        A flight against the site's limits (`limits` of the request). Unknown (null) where the
        flight did not land (waiver, keep-outs) or reach an apogee (ceiling).
      properties:
        above_ceiling:
          description: The apogee went above the ceiling.
          type:
          - boolean
          - 'null'
        inside_waiver:
          description: Landed inside the waiver.
          type:
          - boolean
          - 'null'
        keep_out:
          description: Each keep-out area, in the request's order.
          items:
            $ref: '#/components/schemas/KeepOutVerdict'
          type: array
        stayed_inside:
          description: |-
            It landed, inside the waiver (if one is given), below the ceiling (if one is given) and
            in no keep-out area.
          type: boolean
      required:
      - stayed_inside
      - keep_out
      type: object
    WaiverSpec:
      description: The waiver's ground area.
      oneOf:
      - description: A circle.
        properties:
          circle:
            description: A circle.
            properties:
              center_lon_lat_deg:
                description: 'Its centre, [longitude, latitude] degrees (default: the pad).'
                items:
                  format: double
                  type: number
                type:
                - array
                - 'null'
              radius_m:
                description: Radius, m.
                format: double
                type: number
            required:
            - radius_m
            type: object
        required:
        - circle
        type: object
      - description: A GeoJSON polygon.
        properties:
          polygon:
            $ref: '#/components/schemas/Geometry'
            description: A GeoJSON polygon.
        required:
        - polygon
        type: object
    WarningCode:
      description: What a warning is about.
      enum:
      - static_margin_low
      - static_margin_negative
      - fins_past_aft_end
      - rail_exit_speed_low
      - thrust_to_weight_low
      type: string
    WarningLine:
      description: |-
        A design warning: it does not stop the flight. In a flight's stream, the design's warnings
        come before the first line and a slow rail exit's after the `rail_exit` event.
      properties:
        code:
          $ref: '#/components/schemas/WarningCode'
          description: What it is about.
        message:
          description: For a person.
          type: string
        threshold:
          description: The threshold it is held to.
          format: double
          type: number
        value:
          description: The value found.
          format: double
          type: number
      required:
      - code
      - message
      - value
      - threshold
      type: object
    WindSpec:
      description: 'The wind (where it blows to: east and north components).'
      oneOf:
      - description: The same at every height.
        properties:
          constant:
            description: The same at every height.
            properties:
              east_m_s:
                description: Towards east, m/s.
                format: double
                type: number
              north_m_s:
                description: Towards north, m/s.
                format: double
                type: number
            required:
            - east_m_s
            - north_m_s
            type: object
        required:
        - constant
        type: object
      - description: A table against height above sea level.
        properties:
          table:
            description: A table against height above sea level.
            properties:
              east_m_s:
                description: Towards east, m/s.
                items:
                  format: double
                  type: number
                type: array
              height_m:
                description: Heights, m.
                items:
                  format: double
                  type: number
                type: array
              north_m_s:
                description: Towards north, m/s.
                items:
                  format: double
                  type: number
                type: array
            required:
            - height_m
            - east_m_s
            - north_m_s
            type: object
        required:
        - table
        type: object
      - description: |-
          The same at every height, as a forecast gives it: a speed and the direction it blows
          from, degrees clockwise from north (270: a west wind, blowing towards the east).
        properties:
          from:
            description: |-
              The same at every height, as a forecast gives it: a speed and the direction it blows
              from, degrees clockwise from north (270: a west wind, blowing towards the east).
            properties:
              from_deg:
                description: Where it blows from, degrees clockwise from north.
                format: double
                type: number
              speed_m_s:
                description: Speed, m/s, >= 0.
                format: double
                type: number
            required:
            - speed_m_s
            - from_deg
            type: object
        required:
        - from
        type: object
  securitySchemes:
    api_key:
      description: The same key in its own header.
      in: header
      name: x-api-key
      type: apiKey
    bearer:
      description: An API key, when the server has HPR_API_KEYS or HPR_API_KEYS_FILE.
      scheme: bearer
      type: http
info:
  description: 'Six-degree-of-freedom flight simulation of high-power rockets: single flights and Monte Carlo sweeps, streamed as NDJSON. Every error response has the body `ErrorBody`.'
  license:
    identifier: MIT OR Apache-2.0
    name: MIT OR Apache-2.0
  title: hpr
  version: 0.1.0
openapi: 3.1.0
paths:
  /aerodynamics:
    post:
      operationId: post_aerodynamics
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/AeroRequest'
        required: true
      responses:
        '200':
          content:
            application/x-ndjson:
              schema:
                $ref: '#/components/schemas/AeroLine'
          description: 'NDJSON: one `stability` line, a `warning` line for each design warning, then a `coefficients` line for each Mach number and angle (Mach outer, angle inner), at ISA sea level. The same bytes as `hpr aero`.'
        '400':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: Malformed JSON
        '401':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: An API key is required (when the server has keys)
        '408':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: The body did not arrive in time
        '413':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: Body too large
        '415':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: The body is not declared as JSON
        '422':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: A value is wrong; `path` names it
        '429':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: The key's rate, streams or quota are used up (see Retry-After)
        '503':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: Every flight slot is taken (see Retry-After), or shutting down
      summary: |-
        The rocket's aerodynamic coefficients against Mach and angle of attack, as `hpr aero`
        prints them.
      tags:
      - aerodynamics
  /examples:
    get:
      operationId: get_examples
      responses:
        '200':
          content:
            application/json:
              schema:
                items:
                  $ref: '#/components/schemas/ExampleInfo'
                type: array
      summary: Lists the embedded examples.
      tags:
      - examples
  /examples/{name}:
    get:
      operationId: get_example
      parameters:
      - description: The example's name
        in: path
        name: name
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
      summary: An embedded example's flight, as `hpr example NAME` prints it.
      tags:
      - examples
  /flights:
    post:
      operationId: post_flight
      requestBody:
        content:
          application/json:
            example:
              example: hpr54-j
              output:
                rows_every_s: 0.5
              overrides:
                /launch/inclination_deg: 85
            schema:
              $ref: '#/components/schemas/FlightRequest'
        required: true
      responses:
        '200':
          content:
            application/geo+json:
              schema:
                $ref: '#/components/schemas/FeatureCollection'
            application/vnd.google-earth.kml+xml:
              schema:
                type: string
            application/x-ndjson:
              schema:
                $ref: '#/components/schemas/FlightStreamLine'
            image/svg+xml:
              schema:
                type: string
            text/csv:
              schema:
                type: string
          description: 'The flight in `output.format`. `ndjson` (the default): `event` and `row` lines as the flight reaches them, then one `summary` line (or an `error` line), the same bytes as `hpr fly --rows-every R`. `csv`: a header, then a line per row and event (`event` empty for a row). `geojson`: a FeatureCollection (pad, track, events, apogee, landing, summary). `kml`: the same for Google Earth. `svg`: height, speed and acceleration against time. Each streams what it can; see docs/service.md.'
        '400':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: Malformed JSON
        '401':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: An API key is required (when the server has keys)
        '408':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: The body did not arrive in time
        '413':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: Body too large
        '415':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: The body is not declared as JSON
        '422':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: A value is wrong; `path` names it
        '429':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: The key's rate, streams or quota are used up (see Retry-After)
        '503':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: Every flight slot is taken (see Retry-After), or shutting down
      summary: Flies one flight and streams its events, rows and summary.
      tags:
      - flights
  /healthz:
    get:
      operationId: healthz
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Health'
      security:
      - {}
      summary: The process is up.
      tags:
      - health
  /metrics:
    get:
      operationId: get_metrics
      responses:
        '200':
          content:
            text/plain; version=0.0.4:
              schema:
                type: string
      summary: Counters in the Prometheus text format.
      tags:
      - health
  /readyz:
    get:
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
      security:
      - {}
      summary: |-
        The server takes new work: 503 once it is shutting down, or while its workers are wedged
        (jobs waiting and none finished for `HPR_WEDGED_S`).
      tags:
      - health
  /sweeps:
    post:
      operationId: post_sweep
      requestBody:
        content:
          application/json:
            example:
              dispersion:
                launch.inclination_deg:
                  normal:
                    std: 1
                wind.east_m_s:
                  normal:
                    std: 2
              example: hpr54-j
              output:
                progress_every: 10
              runs: 20
              seed: 42
            schema:
              $ref: '#/components/schemas/SweepRequest'
        required: true
      responses:
        '200':
          content:
            application/geo+json:
              schema:
                $ref: '#/components/schemas/FeatureCollection'
            application/vnd.google-earth.kml+xml:
              schema:
                type: string
            application/x-ndjson:
              schema:
                $ref: '#/components/schemas/SweepStreamLine'
            image/svg+xml:
              schema:
                type: string
            text/csv:
              schema:
                type: string
          description: 'The sweep in `output.format`, the same bytes for any number of worker threads. `ndjson` (the default): one `run` line per run in index order, a `progress` line every `output.progress_every` runs, then one `aggregate` line (or an `error` line). `csv`: a header, then one line per run. `geojson`: a FeatureCollection (pad, each run''s landing and apogee, the ellipses) with the aggregate. `kml`: the same for Google Earth. `svg`: the landing scatter with its ellipses.'
        '400':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: Malformed JSON
        '401':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: An API key is required (when the server has keys)
        '408':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: The body did not arrive in time
        '413':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: Body too large
        '415':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: The body is not declared as JSON
        '422':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: A value is wrong (`invalid_value`), or the sweep is over the server's budget (`over_budget`); `path` names it
        '429':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: The key's rate, streams or quota are used up (see Retry-After)
        '503':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorBody'
          description: Every sweep slot is taken (see Retry-After), or shutting down
      summary: Flies a Monte Carlo sweep and streams one line per run, progress, and the aggregate.
      tags:
      - sweeps
security:
- {}
- bearer: []
- api_key: []
