#!/usr/bin/python3
"""Open3D's FPFH + RANSAC global registration, timed, as the baseline `pare bench --baseline open3d`
compares against. Usage: open3d_fpfh_ransac.py SRC TGT VOXEL [SEED]

The pipeline is Open3D's documented global-registration recipe (voxel down-sampling, normals at
2 voxels, FPFH at 5 voxels, RANSAC on feature matches with edge-length and distance checkers at
1.5 voxels, 100 000 iterations at confidence 0.999). Prints one line:
  seconds S fitness F T t00 t01 ... t33
where S is the wall time from the loaded clouds to the pose (file reading and the import of
Open3D are not counted: they are not part of registering)."""
import sys
import time

import numpy as np
import open3d as o3d


def load(path):
    if path.endswith(".npy"):
        cloud = o3d.geometry.PointCloud()
        cloud.points = o3d.utility.Vector3dVector(np.load(path).astype(np.float64)[:, :3])
        return cloud
    cloud = o3d.io.read_point_cloud(path)
    if not cloud.has_points():
        raise SystemExit(f"open3d_fpfh_ransac.py: {path}: no points read")
    return cloud


def features(cloud, voxel):
    down = cloud.voxel_down_sample(voxel)
    down.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=2 * voxel, max_nn=30))
    fpfh = o3d.pipelines.registration.compute_fpfh_feature(
        down, o3d.geometry.KDTreeSearchParamHybrid(radius=5 * voxel, max_nn=100))
    return down, fpfh


def main():
    if len(sys.argv) not in (4, 5):
        raise SystemExit(__doc__)
    source, target = load(sys.argv[1]), load(sys.argv[2])
    voxel = float(sys.argv[3])
    if len(sys.argv) == 5:
        o3d.utility.random.seed(int(sys.argv[4]))
    reg = o3d.pipelines.registration
    start = time.perf_counter()
    src_down, src_fpfh = features(source, voxel)
    tgt_down, tgt_fpfh = features(target, voxel)
    distance = 1.5 * voxel
    result = reg.registration_ransac_based_on_feature_matching(
        src_down, tgt_down, src_fpfh, tgt_fpfh, True, distance,
        reg.TransformationEstimationPointToPoint(False), 3,
        [reg.CorrespondenceCheckerBasedOnEdgeLength(0.9), reg.CorrespondenceCheckerBasedOnDistance(distance)],
        reg.RANSACConvergenceCriteria(100000, 0.999))
    seconds = time.perf_counter() - start
    values = " ".join(f"{v:.9g}" for v in np.asarray(result.transformation).reshape(-1))
    print(f"seconds {seconds:.4f} fitness {result.fitness:.4f} T {values}")


if __name__ == "__main__":
    main()
