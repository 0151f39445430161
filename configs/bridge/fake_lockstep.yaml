# fake.yaml in lockstep: every valid command runs one period, as fast as the controller
# sends them (reproducible runs for tests; hardware runs only in realtime).
based_on: fake.yaml
timing: lockstep
