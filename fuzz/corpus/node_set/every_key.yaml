domain: 5
namespace: robot1
dds: cyclonedds
grace_period_s: 1.5
vars: {out: "${yaml_dir}/out", n: "3"}
nodes:
  - name: a
    exec: sh
    args: [-c, 'echo ready ${n} $${literal}']
    dds: fastdds
    env: {A: '${out}/${node}', B: '${dds}-${domain}-${namespace}'}
    ready: '^ready [0-9]+$'
    ready_timeout_s: 2.5
    required: false
    transport_args: false
    stop_signal: SIGTERM
  - name: b
    exec: /bin/sh
    after: [a]
    exit_with: true
    stop_signal: INT
