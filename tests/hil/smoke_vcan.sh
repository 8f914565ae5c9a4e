# Guest script (run inside UML by uml_run.sh): one frame through vcan0, captured by candump.
cd "$1" || exit 1
candump -L vcan0 > smoke.candump &
dump=$!
sleep 0.3
cansend vcan0 123#DEADBEEF
sleep 0.3
kill $dump
wait $dump 2>/dev/null
ip -details link show vcan0 > smoke.link
exit 0
