#!/usr/bin/python3
"""Writes the synthetic seed logs of the CSV, MAT and ULog fuzz targets (fuzz/README.md):
small, valid files of the layouts the shipped mappings read, so that the committed corpus
reaches past the readers' header checks without copying any real log (the real logs in
../shared/data are added as seeds at run time by scripts/sanitize.sh).

    /usr/bin/python3 fuzz/make_seeds.py    # rewrites fuzz/corpus/{csv_log,mat_log,ulog}/synthetic_*
"""
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def pad8(b):
    return b + b"\0" * (-len(b) % 8)


def mat_element(kind, payload):
    return struct.pack("<II", kind, len(payload)) + pad8(payload)


def mat_double_matrix(name, rows, cols, column_major):
    flags = mat_element(6, struct.pack("<II", 6, 0))  # miUINT32: mxDOUBLE_CLASS
    dims = mat_element(5, struct.pack("<ii", rows, cols))  # miINT32
    label = mat_element(1, name.encode())  # miINT8
    real = mat_element(9, struct.pack("<%dd" % len(column_major), *column_major))  # miDOUBLE
    return mat_element(14, flags + dims + label + real)  # miMATRIX


def mat_file(variables):
    header = b"MATLAB 5.0 MAT-file, heli fuzz seed".ljust(116, b" ") + b"\0" * 8 + struct.pack("<H", 0x0100) + b"IM"
    return header + b"".join(mat_double_matrix(*v) for v in variables)


def trex_like_mat(n, dt):
    t = [k * dt for k in range(n)]
    inr = [0.1 * math.sin(0.3 * k + c) for c in range(4) for k in range(n)]
    outr = [0.2 * math.cos(0.2 * k + c) for c in range(10) for k in range(n)]
    return mat_file([("t", n, 1, t), ("inr", n, 4, inr), ("outr", n, 10, outr)])


def ulog_message(kind, payload):
    return struct.pack("<HB", len(payload), ord(kind)) + payload


def ulog_file(samples):
    out = b"ULog\x01\x12\x35" + b"\x01" + struct.pack("<Q", 1000)
    out += ulog_message("B", bytes(8) + bytes(8) + bytes(3 * 8))  # flag bits: none, no appended data
    key = b"char[4] sys_name"
    out += ulog_message("I", bytes([len(key)]) + key + b"PX4\0")
    out += ulog_message("F", b"sensor_combined:uint64_t timestamp;float[3] gyro_rad;float[3] accelerometer_m_s2;")
    out += ulog_message("F", b"vehicle_attitude:uint64_t timestamp;float[4] q;")
    out += ulog_message("A", struct.pack("<BH", 0, 0) + b"sensor_combined")
    out += ulog_message("A", struct.pack("<BH", 0, 1) + b"vehicle_attitude")
    for k in range(samples):
        t = 1000000 + 4000 * k
        gyro = [0.01 * math.sin(0.1 * k + c) for c in range(3)]
        acc = [0.1, -0.2, -9.81]
        out += ulog_message("D", struct.pack("<HQ6f", 0, t, *gyro, *acc))
        if k % 3 == 0:
            a = 0.05 * math.sin(0.05 * k)
            out += ulog_message("D", struct.pack("<HQ4f", 1, t, math.cos(a), math.sin(a), 0.0, 0.0))
    return out


def csv_log(columns, n, dt):
    rows = [",".join(columns)]
    for k in range(n):
        rows.append(",".join(["%.3f" % (k * dt)] + ["%.6g" % (0.1 * math.sin(0.2 * k + c)) for c in range(1, len(columns))]))
    return ("\n".join(rows) + "\n").encode()


TREX_COLUMNS = ["t_s", "d_lat", "d_lon", "d_ped", "d_col", "y1_u", "y2_v", "y3_p", "y4_q", "y5_phi", "y6_theta",
                "y7_a_proxy", "y8_b_proxy", "y9_w", "y10_r"]
METTLER_COLUMNS = ["time", "u_body", "v_body", "w_body", "roll_rate", "pitch_rate", "yaw_rate", "roll", "pitch",
                   "delta_lat", "delta_lon", "delta_col", "delta_ped"]


def write(target, name, data):
    path = os.path.join(HERE, "corpus", target, name)
    with open(path, "wb") as f:
        f.write(data)


if __name__ == "__main__":
    write("mat_log", "synthetic_trex550_layout.mat", trex_like_mat(60, 0.01))
    write("mat_log", "synthetic_short.mat", trex_like_mat(3, 0.02))
    write("ulog", "synthetic_px4_layout.ulg", ulog_file(60))
    write("ulog", "synthetic_short.ulg", ulog_file(4))
    write("csv_log", "synthetic_trex550_layout.csv", csv_log(TREX_COLUMNS, 40, 0.01))
    write("csv_log", "synthetic_mettler_r50_layout.csv", csv_log(METTLER_COLUMNS, 40, 0.02))
