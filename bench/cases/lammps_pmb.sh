#!/usr/bin/env bash
# Measures, in one run, LAMMPS peri/pmb (Debian package `lammps`, 2 MPI ranks, a cubic block
# of 27^3 = 19,683 atoms, horizon 3.015 spacings) in bond evaluations per second, beside
# ehmsph's TLSPH link updates per second (2 threads, 20k particles, 2D, one full step per
# "update": F, stress, internal force, viscosity, hourglass control).
# Usage: bench/cases/lammps_pmb.sh [BUILD_DIR]   (needs: apt-get install lammps openmpi-bin)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/release}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
steps=200
n=27
cat > "$work/in.pmb" <<IN
# peri/pmb block: spacing 1 mm, horizon 3.015 spacings (units si)
units           si
boundary        s s s
atom_style      peri
atom_modify     map array
lattice         sc 0.001
region          box block 0 $((n - 1)) 0 $((n - 1)) 0 $((n - 1))
create_box      1 box
create_atoms    1 box
set             group all volume 1.0e-9
set             group all density 2260
pair_style      peri/pmb
pair_coeff      * * 1.0e22 0.003015 0.0005 0.25
neighbor        0.0005 bin
neigh_modify    delay 100 every 100 check yes
comm_modify     vel yes
velocity        all set 0.0 0.0 0.0
fix             1 all nve
timestep        1.0e-9
thermo          $steps
run             $steps
IN
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_WAIT_POLICY=passive
mpirun --oversubscribe -np 2 lmp -in "$work/in.pmb" -log "$work/log.lammps" -screen none
loop=$(grep -m1 "^Loop time" "$work/log.lammps")
seconds=$(echo "$loop" | awk '{print $4}')
# Bonds: ordered pairs within the horizon in the 27^3 block (free surfaces), counted here.
bonds=$(/usr/bin/python3 -c "
import itertools
n=$n; r=3.015
offsets=[(a,b,c) for a in range(-3,4) for b in range(-3,4) for c in range(-3,4) if (a or b or c) and a*a+b*b+c*c<=r*r]
count=0
for a,b,c in offsets:
    count+=(n-abs(a))*(n-abs(b))*(n-abs(c))
print(count)")
lammps_rate=$(/usr/bin/python3 -c "print('%.3g' % ($bonds * $steps / $seconds))")
ours=$("$build/bench/ehm_bench" --benchmark_filter='solid_2d/141/2' --benchmark_min_time=2 2>/dev/null | grep solid_2d)
ours_rate=$(echo "$ours" | sed -n 's/.*link_updates_per_s=\([0-9.]*[kMG]*\)\/s.*/\1/p')
echo "LAMMPS peri/pmb, 2 ranks: $loop"
echo "  $bonds bonds x $steps steps / $seconds s = $lammps_rate bond evaluations/s"
echo "ehmsph TLSPH, 2 threads, 19,881 particles (2D): $ours_rate link updates/s"
