#!/usr/bin/env bash
# check_lcm_types.sh BUILD_DIR SOURCE_DIR — the message types for lcm-spy and scripts:
# a Java class per .lcm type in uavm_lcm.jar, Python types that encode, Java decoding
# what Python encoded (one wire format), and bin/uavm-lcm-spy starting lcm.spy.Spy on this
# JVM and finding every type (headless: it gets as far as opening its window) where Debian's lcm-spy script is
# refused for -Xincgc. Exit 77 (skipped) without a JDK or lcm.jar.
set -euo pipefail
build=$1
src=$2
fail() { echo "FAIL: $*"; exit 1; }
jar=$build/share/uavm/java/uavm_lcm.jar
if [ ! -f "$jar" ]; then
  echo "SKIPPED: no uavm_lcm.jar (no JDK or lcm.jar at configure time: scripts/setup installs liblcm-java, default-jdk-headless)"
  exit 77
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
unzip -l "$jar" > "$dir/jar.txt"
for t in "$src"/drivers/lcm/types/*.lcm; do
  name=$(basename "$t" .lcm)
  grep -q "uavm_lcm/$name.class" "$dir/jar.txt" || fail "$name.class not in uavm_lcm.jar"
  [ -f "$build/generated/python/uavm_lcm/$name.py" ] || fail "no Python type $name"
done
# Python encodes an odometry message ...
PYTHONPATH=$build/generated/python python3 - "$dir/odometry.bin" <<'PY'
import sys
from uavm_lcm import odometry_t
m = odometry_t()
m.utime, m.seq, m.source = 1234567, 42, 1
m.pose.position = [1.5, -2.25, 3.0]
m.pose.yaw = 0.5
m.velocity = [0.1, 0.2, 0.3]
open(sys.argv[1], "wb").write(m.encode())
assert odometry_t.decode(m.encode()).pose.position[1] == -2.25
PY
# ... and Java decodes it.
cat > "$dir/Decode.java" <<'JAVA'
import java.nio.file.*;
public class Decode {
  public static void main(String[] a) throws Exception {
    uavm_lcm.odometry_t m = new uavm_lcm.odometry_t(Files.readAllBytes(Paths.get(a[0])));
    System.out.println("odometry " + m.utime + " " + m.seq + " " + m.source + " " + m.pose.position[1] + " " + m.pose.yaw + " " + m.velocity[2]);
  }
}
JAVA
out=$(java -cp "$jar:/usr/share/java/lcm.jar" "$dir/Decode.java" "$dir/odometry.bin") || fail "Java could not decode: $out"
[ "$out" = "odometry 1234567 42 1 -2.25 0.5 0.3" ] || fail "Java decoded: $out"
# The launcher: the JVM takes its options and runs lcm.spy.Spy (headless, it stops at
# its window).
spy=$build/bin/uavm-lcm-spy
[ -x "$spy" ] || fail "no bin/uavm-lcm-spy"
! grep -v '^#' "$spy" | grep -q Xincgc || fail "the launcher passes -Xincgc"
set +e
JAVA_TOOL_OPTIONS=-Djava.awt.headless=true timeout 20 "$spy" --lcm-url=memq:// > "$dir/spy.out" 2>&1
set -e
! grep -q "Unrecognized option\|Unrecognized VM option\|Could not create the Java Virtual Machine" "$dir/spy.out" || fail "the JVM refused the launcher: $(cat "$dir/spy.out")"
n=$(ls "$src"/drivers/lcm/types/*.lcm | wc -l)
grep -q "Found $n LCM types" "$dir/spy.out" || fail "lcm-spy did not find our $n types: $(cat "$dir/spy.out")"
if [ -x /usr/bin/lcm-spy ]; then
  set +e
  JAVA_TOOL_OPTIONS=-Djava.awt.headless=true timeout 20 /usr/bin/lcm-spy --lcm-url=memq:// > "$dir/debian.out" 2>&1
  set -e
  if grep -q "Unrecognized option: -Xincgc" "$dir/debian.out"; then
    echo "(Debian's lcm-spy script here: 'Unrecognized option: -Xincgc', which the launcher works around)"
  fi
fi
echo "lcm types ok: $out"
