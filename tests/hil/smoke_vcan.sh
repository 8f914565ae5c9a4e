# Guest script (run inside UML by uml_run.sh): frames through vcan0, captured by candump.
# Programs load slowly over hostfs, so the frame is re-sent until candump has logged one.
cd "$1" || exit 1
candump -L vcan0 > smoke.candump &
dump=$!
for i in $(seq 100); do
  cansend vcan0 123#DEADBEEF
  sleep 0.1
  [ -s smoke.candump ] && break
done
sleep 0.2
kill $dump
wait $dump 2>/dev/null
ip -details link show vcan0 > smoke.link
exit 0
