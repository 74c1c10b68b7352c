#!/bin/bash
# Run in an empty folder (it writes demo.mcap, demo.csv and the logs there); roscore on port 11411.
# 60 s `embody record --ros` against `embody sim` with 10 `rostopic hz` subscribers attached.
set -u
export ROS_MASTER_URI=http://127.0.0.1:11411 ROS_IP=127.0.0.1 ROS_HOME=$PWD ROS_LOG_DIR=$PWD/log
E=${EMBODY:-$(dirname "$0")/../target/debug/embody}
roscore -p 11411 > roscore.log 2>&1 & CORE=$!
sleep 4
$E sim --camera-fps 0 > sim.log 2>&1 & SIM=$!
sleep 3
PIDS=()
for i in $(seq 10); do rostopic hz /robot/joint_states > hz$i.log 2>&1 & PIDS+=($!); done
sleep 15
$E record demo.mcap --ros --p-o 0.7,-0.2,0 --p-f 0.6,0.3,0 > record.out 2> record.err & REC=$!
sleep 60
kill -INT $REC; wait $REC; echo "record exit: $?"
kill ${PIDS[@]} $SIM; wait $SIM 2>/dev/null
kill -INT $CORE; wait $CORE 2>/dev/null
cat record.out
