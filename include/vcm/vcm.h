// include/vcm/vcm.h — the umbrella header: everything a program needs to read a cloud, run the
// whole pipeline in one call and write the CLI's outputs.
//
//   #include <vcm/vcm.h>
//   const vcm::PointCloud cloud = vcm::read_point_cloud("scan.ply");
//   const vcm::Estimates e = vcm::estimate(cloud.positions);          // radii derived, as the CLI
//   vcm::write_point_cloud("out.ply", vcm::estimate_columns(e), vcm::estimate_table(cloud.positions, e));
//
// The stages (include/vcm/<stage>/) stay available one by one for those who compose their own.
#pragma once

#include "vcm/errors.h"
#include "vcm/io/point_cloud.h"
#include "vcm/io/read_point_chunks.h"
#include "vcm/io/read_point_cloud.h"
#include "vcm/io/write_point_cloud.h"
#include "vcm/pipeline/estimate.h"
#include "vcm/pipeline/estimate_file.h"
#include "vcm/pipeline/segment_cloud.h"
#include "vcm/pipeline/tiles.h"
#include "vcm/render/png.h"
#include "vcm/render/render.h"
#include "vcm/types.h"
#include "vcm/version.h"
