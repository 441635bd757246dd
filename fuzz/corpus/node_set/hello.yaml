# A node set that runs anywhere (plain /bin/sh nodes, no DDS): build/bin/dtrrt_launch tools/launch/examples/hello.yaml
# It shows readiness, `after`, substitution and how exit_with ends a run. tests/launch runs it.
domain: 58
namespace: demo
dds: fastdds
grace_period_s: 2
vars:
  greeting: hello           # --set greeting=hi overrides it
nodes:
  - name: server
    exec: /bin/sh
    transport_args: false   # /bin/sh does not take --dds/--domain/--namespace
    args: [-c, 'sleep 0.2; echo "listening on domain $DTRRT_DOMAIN"; exec sleep 60']
    ready: 'listening on domain [0-9]+'
    ready_timeout_s: 5
  - name: client
    exec: /bin/sh
    after: [server]
    dds: cyclonedds
    env: {GREETING: '${greeting} from ${node} on ${dds}'}
    transport_args: false
    args: [-c, 'echo "$GREETING"; exec sleep 60']
  - name: monitor
    exec: /bin/sh
    after: [client]
    exit_with: true         # its exit ends the run, with its exit code
    transport_args: false
    args: [-c, 'sleep 0.3; echo "goal reached"; exit 0']
