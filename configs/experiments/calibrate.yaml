description: >
  DOB-DPF paper, section 4.2 (Fig. 8): the HTMs of the tracking system. The worktable
  frame comes from trackers T2 (origin), T3 (x axis) and T4 (xy plane); the robot frame
  from T1 while the conventional controller moves the flange along the robot's x, y and
  z axes, and from where T1 rests between those moves.
emulator_config: ../emulator/dobdpf.yaml
controller: ../controller/dobdpf_conventional.yaml
t1_in_flange_m: [0.0, 0.05, 0.0]   # T1's clamp, from its drawing (as the controller has it)
flange_tracker: t1                  # the emulator config's names of T1 and of T2-T4
worktable_trackers: [t2, t3, t4]    # origin, on the x axis, in the xy plane
program:
  tool_direction: [0, 0, -1]
  segments:
    - {type: dwell, duration_s: 0.3}
    - {type: linear, to_mm: [400, 0, 200], feed_mm_s: 50}
    - {type: dwell, duration_s: 0.6, tag: rest}
    - {type: linear, to_mm: [500, 0, 200], feed_mm_s: 50, tag: x}
    - {type: dwell, duration_s: 0.6, tag: rest}
    - {type: linear, to_mm: [400, 0, 200], feed_mm_s: 50}
    - {type: dwell, duration_s: 0.6, tag: rest}
    - {type: linear, to_mm: [400, 100, 200], feed_mm_s: 50, tag: y}
    - {type: dwell, duration_s: 0.6, tag: rest}
    - {type: linear, to_mm: [400, 0, 200], feed_mm_s: 50}
    - {type: dwell, duration_s: 0.6, tag: rest}
    - {type: linear, to_mm: [400, 0, 300], feed_mm_s: 50, tag: z}
    - {type: dwell, duration_s: 0.6, tag: rest}
