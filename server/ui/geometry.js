// Rotations and rigid transforms for the dashboard, on plain arrays: a 4x4 matrix is an array of
// four rows, a 3x3 rotation an array of three. Conventions are the daemon's (README
// "Conventions"): Hamilton quaternions scalar first, w >= 0; rotation vectors axis * angle in
// radians; vendor formats as the pose parser reads them.

const DEG = 180 / Math.PI;

export const rotationOf = (M) => [0, 1, 2].map((r) => [M[r][0], M[r][1], M[r][2]]);
export const translationOf = (M) => [M[0][3], M[1][3], M[2][3]];

export function mul3(A, B) {
  const C = [
    [0, 0, 0],
    [0, 0, 0],
    [0, 0, 0],
  ];
  for (let r = 0; r < 3; r++)
    for (let c = 0; c < 3; c++) C[r][c] = A[r][0] * B[0][c] + A[r][1] * B[1][c] + A[r][2] * B[2][c];
  return C;
}

export const transpose3 = (A) => [0, 1, 2].map((r) => [A[0][r], A[1][r], A[2][r]]);

// Shepperd's method: stable for every rotation, including angles near 180°.
export function quaternionOf(R) {
  const t = R[0][0] + R[1][1] + R[2][2];
  let w, x, y, z;
  if (t > 0) {
    const s = 2 * Math.sqrt(1 + t);
    w = s / 4;
    x = (R[2][1] - R[1][2]) / s;
    y = (R[0][2] - R[2][0]) / s;
    z = (R[1][0] - R[0][1]) / s;
  } else if (R[0][0] > R[1][1] && R[0][0] > R[2][2]) {
    const s = 2 * Math.sqrt(1 + R[0][0] - R[1][1] - R[2][2]);
    w = (R[2][1] - R[1][2]) / s;
    x = s / 4;
    y = (R[0][1] + R[1][0]) / s;
    z = (R[0][2] + R[2][0]) / s;
  } else if (R[1][1] > R[2][2]) {
    const s = 2 * Math.sqrt(1 + R[1][1] - R[0][0] - R[2][2]);
    w = (R[0][2] - R[2][0]) / s;
    x = (R[0][1] + R[1][0]) / s;
    y = s / 4;
    z = (R[1][2] + R[2][1]) / s;
  } else {
    const s = 2 * Math.sqrt(1 + R[2][2] - R[0][0] - R[1][1]);
    w = (R[1][0] - R[0][1]) / s;
    x = (R[0][2] + R[2][0]) / s;
    y = (R[1][2] + R[2][1]) / s;
    z = s / 4;
  }
  const n = Math.hypot(w, x, y, z) * (w < 0 ? -1 : 1);
  return [w / n, x / n, y / n, z / n];
}

// {axis (unit), angle (rad, 0..π)}; axis [0,0,1] for the identity.
export function axisAngleOf(R) {
  const [w, x, y, z] = quaternionOf(R);
  const s = Math.hypot(x, y, z);
  if (s < 1e-15) return { axis: [0, 0, 1], angle: 0 };
  return { axis: [x / s, y / s, z / s], angle: 2 * Math.atan2(s, w) };
}

export function rotationVectorOf(R) {
  const { axis, angle } = axisAngleOf(R);
  return axis.map((v) => v * angle);
}

export const rotationAngleDeg = (R) => axisAngleOf(R).angle * DEG;

// [a, b, c] in radians with R = Rz(a) Ry(b) Rx(c); b in [-π/2, π/2]. At b = ±90° (gimbal lock)
// c is set to 0 and a carries the whole rotation about z.
export function eulerZYX(R) {
  const sb = -R[2][0];
  if (Math.abs(sb) > 1 - 1e-12) {
    const b = (Math.sign(sb) * Math.PI) / 2;
    return [Math.atan2(-R[0][1], R[1][1]), b, 0];
  }
  return [Math.atan2(R[1][0], R[0][0]), Math.asin(sb), Math.atan2(R[2][1], R[2][2])];
}

// The transform in each robot controller's own format. `unit` is the matrix's length unit.
export function vendorFormats(M, unit) {
  const R = rotationOf(M);
  const t = translationOf(M);
  const toMm = unit === "mm" ? 1 : 1000;
  const toM = unit === "mm" ? 0.001 : 1;
  const mm = t.map((v) => v * toMm);
  const [a, b, c] = eulerZYX(R).map((v) => v * DEG);
  const q = quaternionOf(R);
  return [
    {
      key: "ur",
      name: "UR",
      labels: ["x", "y", "z", "rx", "ry", "rz"],
      units: "m, rad (rotation vector)",
      values: [...t.map((v) => v * toM), ...rotationVectorOf(R)],
      digits: [6, 6, 6, 6, 6, 6],
    },
    {
      key: "kuka",
      name: "KUKA",
      labels: ["X", "Y", "Z", "A", "B", "C"],
      units: "mm, deg; Rz(A)·Ry(B)·Rx(C)",
      values: [...mm, a, b, c],
      digits: [3, 3, 3, 4, 4, 4],
    },
    {
      key: "abb",
      name: "ABB",
      labels: ["x", "y", "z", "q1", "q2", "q3", "q4"],
      units: "mm; quaternion, q1 = w",
      values: [...mm, ...q],
      digits: [3, 3, 3, 7, 7, 7, 7],
    },
    {
      key: "fanuc",
      name: "FANUC",
      labels: ["X", "Y", "Z", "W", "P", "R"],
      units: "mm, deg; Rz(R)·Ry(P)·Rx(W)",
      values: [...mm, c, b, a],
      digits: [3, 3, 3, 4, 4, 4],
    },
    {
      key: "yaskawa",
      name: "Yaskawa",
      labels: ["X", "Y", "Z", "Rx", "Ry", "Rz"],
      units: "mm, deg; Rz·Ry·Rx",
      values: [...mm, c, b, a],
      digits: [3, 3, 3, 4, 4, 4],
    },
  ];
}

// Rotation angle (deg) and translation distance between two 4x4 transforms.
export function transformDistance(M1, M2) {
  const dR = mul3(transpose3(rotationOf(M1)), rotationOf(M2));
  const t1 = translationOf(M1);
  const t2 = translationOf(M2);
  return {
    rotationDeg: rotationAngleDeg(dR),
    translation: Math.hypot(t1[0] - t2[0], t1[1] - t2[1], t1[2] - t2[2]),
  };
}

// The rotation axes of the robot motions the solver sees (A = inv(G_i) G_j eye-in-hand, in the
// flange frame; A = G_i inv(G_j) eye-to-hand, in the base frame), for all pairs i < j or
// consecutive stops; motions rotating less than minDeg carry no axis and are left out. At most
// `limit` motions (evenly sampled beyond it).
export function motionAxes(robotMatrices, configuration, pairing, minDeg, limit = 20000) {
  const Rs = robotMatrices.map(rotationOf);
  const pairs = [];
  for (let i = 0; i < Rs.length; i++) {
    if (pairing === "consecutive") {
      if (i + 1 < Rs.length) pairs.push([i, i + 1]);
    } else {
      for (let j = i + 1; j < Rs.length; j++) pairs.push([i, j]);
    }
  }
  const step = Math.max(1, pairs.length / limit);
  const out = [];
  for (let k = 0; k < pairs.length; k += step) {
    const [i, j] = pairs[Math.floor(k)];
    const A =
      configuration === "eye_to_hand"
        ? mul3(Rs[i], transpose3(Rs[j]))
        : mul3(transpose3(Rs[i]), Rs[j]);
    const { axis, angle } = axisAngleOf(A);
    const deg = angle * DEG;
    if (deg >= minDeg) out.push({ axis, angleDeg: deg });
  }
  return { axes: out, motionCount: pairs.length };
}

// Eigenvalues (descending) of a symmetric 3x3 matrix, by Jacobi rotations.
export function symmetricEigenvalues3(S) {
  const a = S.map((r) => r.slice());
  for (let sweep = 0; sweep < 50; sweep++) {
    const off = a[0][1] ** 2 + a[0][2] ** 2 + a[1][2] ** 2;
    if (off < 1e-30) break;
    for (const [p, q] of [
      [0, 1],
      [0, 2],
      [1, 2],
    ]) {
      if (Math.abs(a[p][q]) < 1e-300) continue;
      const theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
      const t = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
      const c = 1 / Math.sqrt(t * t + 1);
      const s = t * c;
      for (let k = 0; k < 3; k++) {
        const akp = a[k][p];
        const akq = a[k][q];
        a[k][p] = c * akp - s * akq;
        a[k][q] = s * akp + c * akq;
      }
      for (let k = 0; k < 3; k++) {
        const apk = a[p][k];
        const aqk = a[q][k];
        a[p][k] = c * apk - s * aqk;
        a[q][k] = s * apk + c * aqk;
      }
    }
  }
  return [a[0][0], a[1][1], a[2][2]].sort((x, y) => y - x);
}

// How well the axes (as lines: a and -a alike) cover the directions: the normalised eigenvalues
// of Σ a aᵀ (1, 0, 0 = one axis; ½, ½, 0 = a plane; ⅓ each = all directions), the widest angle
// between two axes, and a verdict in plain words.
export function axisCoverage(axes, minAxisAngleDeg = 10) {
  if (axes.length === 0) {
    return {
      eig: [0, 0, 0],
      widestDeg: 0,
      verdict: "no usable motions yet: move and rotate the robot between stops",
      level: "bad",
    };
  }
  const S = [
    [0, 0, 0],
    [0, 0, 0],
    [0, 0, 0],
  ];
  for (const { axis } of axes)
    for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) S[r][c] += axis[r] * axis[c];
  const eig = symmetricEigenvalues3(S).map((v) => Math.max(0, v) / axes.length);
  // The widest angle between two lines, against a sample so that it stays cheap.
  const sample =
    axes.length > 400 ? axes.filter((_, k) => k % Math.ceil(axes.length / 400) === 0) : axes;
  let widest = 0;
  for (let i = 0; i < sample.length; i++)
    for (let j = i + 1; j < sample.length; j++) {
      const u = sample[i].axis;
      const v = sample[j].axis;
      const d = Math.min(1, Math.abs(u[0] * v[0] + u[1] * v[1] + u[2] * v[2]));
      widest = Math.max(widest, Math.acos(d) * DEG);
    }
  let verdict;
  let level;
  if (widest < minAxisAngleDeg) {
    verdict = "all motions rotate about one axis: rotate the tool about a second axis";
    level = "bad";
  } else if (eig[2] < 0.02) {
    verdict =
      "the axes lie in one plane: add rotations about an axis out of that plane (tilt the tool)";
    level = "warn";
  } else if (eig[2] < 0.08) {
    verdict =
      "the axes cover all directions, one of them thinly: a few more tilted stops would help";
    level = "ok";
  } else {
    verdict = "the axes cover all directions well";
    level = "good";
  }
  return { eig, widestDeg: widest, verdict, level };
}

export { DEG };
