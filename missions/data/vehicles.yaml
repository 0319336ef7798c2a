# riskplan vehicle catalogue. Embedded in the library at build time (missions/CMakeLists.txt);
# a mission names a vehicle here with `vehicle: <name>`. Keys are described in
# missions/README.md ("Vehicle"); the same reader reads vehicles written inline in missions.
#
# Sources:
#   001 = Primatesta et al. 2020, Table 2 (seeds/001_c9bf83cdca179db4.txt)
#   003 = la Cour-Harbo 2020, Table I (seeds/003_19ebd012b57c7fae.txt)
#   004 = la Cour-Harbo 2019, Table 2 (seeds/004_5fac0bc6e9c22336.txt)
# Every value the papers do not give is an assumption and is marked "# assumed" with its reason.
# The assumed performance data (wing area, polar, C_L,max, load factor, power, rotors) were sized
# so that each fixed wing flies level and turns at 10 deg/s at its cruise speed at 50 m within
# C_L,max and its power, and each rotorcraft hovers and reaches its top speed (tests check this).
# Common assumptions:
#   - induced_drag_k = 1 / (pi e AR) with Oswald factor e = 0.75 (0.80 for Penguin C) and
#     AR = span^2 / wing area.
#   - impact areas scale with the frontal area in the ratios of 004 Table 2 (Penguin C: 200 cm^2
#     ballistic and 50 cm^2 glide for 0.1 m^2 frontal area), i.e. 0.2 and 0.05 x frontal area.
#   - rotorcraft: induced power factor kappa = 1.15 (momentum theory with typical losses).
format: riskplan-vehicles/1
vehicles:
  - name: Talon
    type: fixed_wing
    mass_kg: 3.75                  # 001
    max_power_w: 300               # assumed: propulsive power of a 2216-class motor and 10" prop
    cruise_speed_mps: 18           # 001: mean initial horizontal speed N(18, 2.5)
    endurance_s: 4500              # 001: 1.25 h
    fixed_wing:
      wing_area_m2: 0.43           # assumed: X-UAV Talon planform (span 1.718 m, mean chord 0.25 m)
      wing_span_m: 1.718           # published X-UAV Talon span
      cd0: 0.035                   # assumed: typical small foam airframe with pusher pod
      induced_drag_k: 0.0618       # assumed: e = 0.75, AR = 6.86
      cl_max: 1.2                  # assumed: flat-bottomed airfoil, no flaps
      load_factor_max: 3.5         # assumed: foam airframe with carbon spar
    descent:
      frontal_area_m2: 0.1         # 001
      ballistic_drag_coef: {mean: 0.9, std: 0.2}          # 001
      initial_speed_mps: {mean: 18, std: 2.5}             # 001
      initial_vertical_speed_mps: {mean: 0, std: 1}       # 001
      glide_speed_mps: 16          # 001
      glide_ratio: {mean: 12, std: 2}                     # 001
      parachute_area_m2: 1         # 001
      parachute_drag_coef: {mean: 1.3, std: 0.2}          # 001
      parachute_deploy_delay_s: 2  # 001
      impact_area_ballistic_m2: 0.02   # assumed: 0.2 x frontal area (004 ratio)
      impact_area_glide_m2: 0.005      # assumed: 0.05 x frontal area (004 ratio)
      characteristic_radius_m: 0.88    # 001 (radius)
    notes: >-
      001 Table 2. Assumed (not in 001): max_power_w, wing_area_m2, cd0, induced_drag_k, cl_max,
      load_factor_max, impact areas; wing_span_m is the published X-UAV Talon span (001 gives a
      radius of 0.88 m). Cruise speed is the mean of 001's initial speed.

  - name: Phantom 4
    type: rotorcraft
    mass_kg: 1.4                   # 001
    max_power_w: 350               # assumed: 4 motors of about 90 W each at full throttle
    cruise_speed_mps: 10           # assumed: mean initial speed of 003 Table I, N(10, 3)
    endurance_s: 1200              # 001: 20 min
    rotorcraft:
      rotor_radius_m: 0.12         # published: 9.4-inch propellers
      rotor_count: 4
      induced_power_factor: 1.15   # assumed
      parasite_drag_area_m2: 0.015 # assumed: C_D about 0.75 on 0.02 m^2 frontal area
      max_speed_mps: 15            # 001: initial speed U(0, 15)
    descent:
      frontal_area_m2: 0.02        # 001
      ballistic_drag_coef: {mean: 0.7, std: 0.2}          # 001
      initial_speed_mps: {min: 0, max: 15}                # 001
      initial_vertical_speed_mps: {mean: 0, std: 1}       # 001
      glide_speed_mps: 7.5         # 001
      glide_ratio: {mean: 2.7, std: 0.8}                  # 001
      parachute_area_m2: 0.5       # 001
      parachute_drag_coef: {mean: 0.9, std: 0.2}          # 001
      parachute_deploy_delay_s: 2  # 001
      impact_area_ballistic_m2: 0.004  # assumed: 0.2 x frontal area (004 ratio)
      impact_area_glide_m2: 0.001      # assumed: 0.05 x frontal area (004 ratio)
      characteristic_radius_m: 0.2     # 001 (radius); published diagonal 350 mm
    notes: >-
      001 Table 2. Assumed (not in 001): max_power_w, cruise_speed_mps (003's mean speed),
      induced_power_factor, parasite_drag_area_m2, impact areas; rotor_radius_m from the
      published 9.4-inch propellers.

  - name: Inspire 2
    type: rotorcraft
    mass_kg: 4.25                  # 001
    max_power_w: 1500              # assumed: 4 motors of about 375 W each at full throttle
    cruise_speed_mps: 12           # assumed: a typical survey speed, below the 20 m/s top speed
    endurance_s: 1500              # 001: 25 min
    rotorcraft:
      rotor_radius_m: 0.19         # published: 15-inch propellers
      rotor_count: 4
      induced_power_factor: 1.15   # assumed
      parasite_drag_area_m2: 0.03  # assumed: C_D about 0.75 on 0.04 m^2 frontal area
      max_speed_mps: 20            # 001: initial speed U(0, 20)
    descent:
      frontal_area_m2: 0.04        # 001
      ballistic_drag_coef: {mean: 0.7, std: 0.2}          # 001
      initial_speed_mps: {min: 0, max: 20}                # 001
      initial_vertical_speed_mps: {mean: 0, std: 1}       # 001
      glide_speed_mps: 10          # 001
      glide_ratio: {mean: 2.7, std: 0.8}                  # 001
      parachute_area_m2: 1         # 001
      parachute_drag_coef: {mean: 1.3, std: 0.2}          # 001
      parachute_deploy_delay_s: 2  # 001
      impact_area_ballistic_m2: 0.008  # assumed: 0.2 x frontal area (004 ratio)
      impact_area_glide_m2: 0.002      # assumed: 0.05 x frontal area (004 ratio)
      characteristic_radius_m: 0.4     # 001 (radius)
    notes: >-
      001 Table 2. Assumed (not in 001): max_power_w, cruise_speed_mps, induced_power_factor,
      parasite_drag_area_m2, impact areas; rotor_radius_m from the published 15-inch propellers.

  - name: Disco
    type: fixed_wing
    mass_kg: 0.75                  # 001
    max_power_w: 100               # assumed: small outrunner, about 4 times the cruise power
    cruise_speed_mps: 15           # 001: mean initial horizontal speed N(15, 2.5)
    endurance_s: 2700              # 001: 45 min
    fixed_wing:
      wing_area_m2: 0.2            # assumed: flying wing of 1.15 m span, mean chord 0.17 m
      wing_span_m: 1.15            # 001 radius 0.575 m (published Parrot Disco span 1.15 m)
      cd0: 0.04                    # assumed: small foam flying wing
      induced_drag_k: 0.0642       # assumed: e = 0.75, AR = 6.61
      cl_max: 1.1                  # assumed: reflexed flying-wing airfoil
      load_factor_max: 3.5         # assumed: foam airframe
    descent:
      frontal_area_m2: 0.07        # 001
      ballistic_drag_coef: {mean: 0.9, std: 0.2}          # 001
      initial_speed_mps: {mean: 15, std: 2.5}             # 001
      initial_vertical_speed_mps: {mean: 0, std: 1}       # 001
      glide_speed_mps: 12          # 001
      glide_ratio: {mean: 12, std: 2}                     # 001
      parachute_area_m2: 0.5       # 001
      parachute_drag_coef: {mean: 1.3, std: 0.2}          # 001
      parachute_deploy_delay_s: 2  # 001
      impact_area_ballistic_m2: 0.014  # assumed: 0.2 x frontal area (004 ratio)
      impact_area_glide_m2: 0.0035     # assumed: 0.05 x frontal area (004 ratio)
      characteristic_radius_m: 0.575   # 001 (radius)
    notes: >-
      001 Table 2. Assumed (not in 001): max_power_w, wing_area_m2, cd0, induced_drag_k, cl_max,
      load_factor_max, impact areas; wing_span_m is twice 001's radius (the published span).

  - name: Mavic
    type: rotorcraft
    mass_kg: 0.7                   # 001
    max_power_w: 200               # assumed: 4 motors of about 50 W each at full throttle
    cruise_speed_mps: 10           # assumed: as the Phantom 4
    endurance_s: 1200              # 001: 20 min
    rotorcraft:
      rotor_radius_m: 0.105        # published: Mavic Pro 8.3-inch propellers
      rotor_count: 4
      induced_power_factor: 1.15   # assumed
      parasite_drag_area_m2: 0.01  # assumed: folded compact body
      max_speed_mps: 15            # 001: initial speed U(0, 15)
    descent:
      frontal_area_m2: 0.02        # 001
      ballistic_drag_coef: {mean: 0.7, std: 0.2}          # 001
      initial_speed_mps: {min: 0, max: 15}                # 001
      initial_vertical_speed_mps: {mean: 0, std: 1}       # 001
      glide_speed_mps: 7.5         # 001
      glide_ratio: {mean: 2.7, std: 0.8}                  # 001
      parachute_area_m2: 0.5       # 001
      parachute_drag_coef: {mean: 0.5, std: 0.2}          # 001
      parachute_deploy_delay_s: 2  # 001
      impact_area_ballistic_m2: 0.004  # assumed: 0.2 x frontal area (004 ratio)
      impact_area_glide_m2: 0.001      # assumed: 0.05 x frontal area (004 ratio)
      characteristic_radius_m: 0.2     # 001 (radius)
    notes: >-
      001 Table 2 (DJI Mavic Pro). Assumed (not in 001): max_power_w, cruise_speed_mps,
      induced_power_factor, parasite_drag_area_m2, impact areas; rotor_radius_m from the
      published 8.3-inch propellers.

  - name: Bebop
    type: rotorcraft
    mass_kg: 0.5                   # 001
    max_power_w: 150               # assumed: 4 motors of about 38 W each at full throttle
    cruise_speed_mps: 10           # assumed: as the Phantom 4
    endurance_s: 1500              # 001: 25 min
    rotorcraft:
      rotor_radius_m: 0.076        # published: Bebop 2 6-inch propellers
      rotor_count: 4
      induced_power_factor: 1.15   # assumed
      parasite_drag_area_m2: 0.01  # assumed: C_D about 0.5 on 0.02 m^2 frontal area
      max_speed_mps: 15            # 001: initial speed U(0, 15)
    descent:
      frontal_area_m2: 0.02        # 001
      ballistic_drag_coef: {mean: 0.7, std: 0.2}          # 001
      initial_speed_mps: {min: 0, max: 15}                # 001
      initial_vertical_speed_mps: {mean: 0, std: 1}       # 001
      glide_speed_mps: 7.5         # 001
      glide_ratio: {mean: 2.7, std: 0.8}                  # 001
      parachute_area_m2: 0.5       # 001
      parachute_drag_coef: {mean: 0.3, std: 0.2}          # 001
      parachute_deploy_delay_s: 2  # 001
      impact_area_ballistic_m2: 0.004  # assumed: 0.2 x frontal area (004 ratio)
      impact_area_glide_m2: 0.001      # assumed: 0.05 x frontal area (004 ratio)
      characteristic_radius_m: 0.25    # 001 (radius)
    notes: >-
      001 Table 2 (Parrot Bebop, printed "Bepop"). Assumed (not in 001): max_power_w,
      cruise_speed_mps, induced_power_factor, parasite_drag_area_m2, impact areas; rotor_radius_m
      from the published 6-inch propellers.

  - name: Talon (003)
    type: fixed_wing
    mass_kg: 3.75                  # 003
    max_power_w: 300               # assumed: as Talon
    cruise_speed_mps: 18           # 003: mean initial horizontal speed N(18, 3)
    endurance_s: 4500              # 001: 1.25 h (not in 003)
    fixed_wing:
      wing_area_m2: 0.43           # assumed: as Talon
      wing_span_m: 1.718           # published X-UAV Talon span
      cd0: 0.035                   # assumed: as Talon
      induced_drag_k: 0.0618       # assumed: as Talon
      cl_max: 1.2                  # assumed: as Talon
      load_factor_max: 3.5         # assumed: as Talon
    descent:
      frontal_area_m2: 0.1         # 003
      ballistic_drag_coef: {mean: 0.9, std: 0.2}          # 003
      initial_speed_mps: {mean: 18, std: 3}               # 003
      initial_vertical_speed_mps: {mean: 0, std: 4}       # 003
      glide_speed_mps: 16          # 001 (not in 003)
      glide_ratio: {mean: 12, std: 2}                     # 001 (not in 003)
      parachute_area_m2: 1         # 001 (not in 003)
      parachute_drag_coef: {mean: 1.3, std: 0.2}          # 001 (not in 003)
      parachute_deploy_delay_s: 2  # 001 (not in 003)
      impact_area_ballistic_m2: 0.02   # assumed: as Talon
      impact_area_glide_m2: 0.005      # assumed: as Talon
      characteristic_radius_m: 0.88    # 001 (not in 003)
    notes: >-
      003 Table I: mass, frontal area, drag coefficient and the speed distributions (wider than
      001's). Glide, parachute, radius and endurance from 001 Table 2. Assumed (as for Talon):
      max_power_w, wing_area_m2, cd0, induced_drag_k, cl_max, load_factor_max, impact areas.

  - name: Phantom 4 (003)
    type: rotorcraft
    mass_kg: 1.4                   # 003
    max_power_w: 350               # assumed: as Phantom 4
    cruise_speed_mps: 10           # 003: mean initial horizontal speed N(10, 3)
    endurance_s: 1200              # 001: 20 min (not in 003)
    rotorcraft:
      rotor_radius_m: 0.12         # published: 9.4-inch propellers
      rotor_count: 4
      induced_power_factor: 1.15   # assumed
      parasite_drag_area_m2: 0.015 # assumed: as Phantom 4
      max_speed_mps: 15            # 001 (not in 003)
    descent:
      frontal_area_m2: 0.02        # 003
      ballistic_drag_coef: {mean: 0.7, std: 0.2}          # 003
      initial_speed_mps: {mean: 10, std: 3}               # 003
      initial_vertical_speed_mps: {mean: 0, std: 2}       # 003
      glide_speed_mps: 7.5         # 001 (not in 003)
      glide_ratio: {mean: 2.7, std: 0.8}                  # 001 (not in 003)
      parachute_area_m2: 0.5       # 001 (not in 003)
      parachute_drag_coef: {mean: 0.9, std: 0.2}          # 001 (not in 003)
      parachute_deploy_delay_s: 2  # 001 (not in 003)
      impact_area_ballistic_m2: 0.004  # assumed: as Phantom 4
      impact_area_glide_m2: 0.001      # assumed: as Phantom 4
      characteristic_radius_m: 0.2     # 001 (not in 003)
    notes: >-
      003 Table I: mass, frontal area, drag coefficient and the speed distributions (a normal
      horizontal speed instead of 001's uniform one). Glide, parachute, radius, top speed and
      endurance from 001 Table 2. Assumed (as for Phantom 4): max_power_w,
      induced_power_factor, parasite_drag_area_m2, impact areas.

  - name: Penguin C
    type: fixed_wing
    mass_kg: 16                    # 004
    max_power_w: 1000              # assumed: propulsive power of a 28 cc two-stroke engine
    cruise_speed_mps: 21           # 004
    endurance_s: 14400             # 004: 4 h
    fixed_wing:
      wing_area_m2: 0.79           # assumed: published wing area of the Penguin B (same 3.3 m span)
      wing_span_m: 3.3             # published Penguin C span
      cd0: 0.03                    # assumed: clean composite airframe
      induced_drag_k: 0.0289       # assumed: e = 0.80, AR = 13.8
      cl_max: 1.5                  # assumed: high-lift airfoil with flaps
      load_factor_max: 3.8         # assumed: utility-category composite airframe
    descent:
      frontal_area_m2: 0.1         # 004 (area for drag at ballistic descent)
      ballistic_drag_coef: {mean: 0.9, std: 0.2}          # 004
      initial_speed_mps: {mean: 21, std: 2.5}             # assumed: cruise speed, 001's spread
      initial_vertical_speed_mps: {mean: 0, std: 1}       # assumed: as 001's fixed wings
      glide_speed_mps: 16          # 004
      glide_ratio: {mean: 12, std: 2}                     # 004
      parachute_area_m2: 12.57     # 004
      parachute_drag_coef: {mean: 1.14, std: 0.2}         # 004
      parachute_deploy_delay_s: 2  # 004
      impact_area_ballistic_m2: 0.02   # 004: 200 cm^2
      impact_area_glide_m2: 0.005      # 004: 50 cm^2
      characteristic_radius_m: 1.65    # assumed: half the published 3.3 m span
    notes: >-
      004 Table 2 ("imaginary Penguin C"). Assumed (not in 004): max_power_w, wing_area_m2, cd0,
      induced_drag_k, cl_max, load_factor_max, initial speed distributions and
      characteristic_radius_m; wing_span_m is the published span.
