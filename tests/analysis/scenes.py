"""Small LAMMPS scenes the analysis tests run (their outputs are what the readers read)."""

# 108 wet grains on a jittered fcc lattice in a triclinic cell, with velocities: every deck
# that needs a small wet packing starts from it and adds its fixes, computes and outputs
WET_FCC_PACKING = """
units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
boundary p p p
lattice fcc 1.47
region box prism 0 3 0 3 0 3 0 0 0 units lattice
create_box 1 box
create_atoms 1 box
set type 1 diameter 1.0 density 1.909859
displace_atoms all random 0.03 0.03 0.03 4928 units box
velocity all create 0.0005 4928 mom yes rot no dist gaussian
pair_style granular/wet
pair_coeff * * young 1e4 poisson 0.3 friction 0.3 damping 0.3 capillary 0.1 1e-3
neighbor 0.15 bin
neigh_modify every 1 delay 0 check yes
timestep 0.001
"""
