"""Writes data/urdf/tractor_3_trailers.urdf: pfaff_robots::trailers::NTrailer<3> with
NTrailerParams::TYPICAL as a URDF (massless wheels), for the wheeled-URDF tests
(crates/robots/tests/it/wheeled.rs). Run from the repository root: python3 scripts/make_trailers_urdf.py
"""

CYL = ('<collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>'
       '<geometry><cylinder radius="0.1" length="0.04"/></geometry></collision>')


def main():
    lines = [
        '<?xml version="1.0"?>',
        '<!-- A tractor with three on-axle trailers: pfaff_robots::trailers::NTrailer<3> with',
        '     NTrailerParams::TYPICAL (tractor 30 kg, yaw inertia 1.5 kg m2 about its centre of mass',
        '     0.2 m ahead of its axle; each trailer 10 kg and 0.5 kg m2 at its axle midpoint, hitched',
        '     0.8 m ahead of it at the previous axle midpoint). Written for pfaff by',
        "     scripts/make_trailers_urdf.py (data/urdf/README.md). Wheels (radius 0.1 m, the tractor's",
        '     0.2 m either side of its axle midpoint, one per trailer) are massless, so that the kinetic',
        "     energy is the NTrailer model's exactly. -->",
        '<robot name="tractor_3_trailers">',
        '  <link name="tractor">',
        '    <inertial><origin xyz="0.2 0 0" rpy="0 0 0"/><mass value="30"/>',
        '      <inertia ixx="1.5" ixy="0" ixz="0" iyy="1.5" iyz="0" izz="1.5"/></inertial>',
        '  </link>',
    ]
    for side, y in (("left", 0.2), ("right", -0.2)):
        lines += [
            f'  <link name="tractor_{side}_wheel">{CYL}</link>',
            f'  <joint name="tractor_{side}_wheel_joint" type="continuous">',
            f'    <parent link="tractor"/><child link="tractor_{side}_wheel"/>',
            f'    <origin xyz="0 {y} 0" rpy="0 0 0"/><axis xyz="0 1 0"/>',
            '  </joint>',
        ]
    parent, hitch_x = "tractor", 0.0
    for i in (1, 2, 3):
        lines += [
            f'  <link name="trailer{i}">',
            '    <inertial><origin xyz="-0.8 0 0" rpy="0 0 0"/><mass value="10"/>',
            '      <inertia ixx="0.5" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="0.5"/></inertial>',
            '  </link>',
            f'  <joint name="hitch{i}" type="continuous">',
            f'    <parent link="{parent}"/><child link="trailer{i}"/>',
            f'    <origin xyz="{hitch_x} 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>',
            '  </joint>',
            f'  <link name="trailer{i}_wheel">{CYL}</link>',
            f'  <joint name="trailer{i}_wheel_joint" type="continuous">',
            f'    <parent link="trailer{i}"/><child link="trailer{i}_wheel"/>',
            '    <origin xyz="-0.8 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>',
            '  </joint>',
        ]
        parent, hitch_x = f"trailer{i}", -0.8
    lines.append('</robot>')
    with open("data/urdf/tractor_3_trailers.urdf", "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
