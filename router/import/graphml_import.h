#ifndef EVROUTE_ROUTER_IMPORT_GRAPHML_IMPORT_H_
#define EVROUTE_ROUTER_IMPORT_GRAPHML_IMPORT_H_

#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "router/import/profile.h"
#include "router/import/road_input.h"

namespace evr {

// Reads a GraphML road graph (OSMnx output or the ETISplus Germany graph) into `out`, appending.
// Nodes need lon/lat as "x"/"y" (OSMnx) or "position_x"/"position_y"; edges a length as "length"
// (metres) or "distance" (km), else the haversine length is used. Optional edge attributes:
// "highway" (else the profile's graphml_default_class), "maxspeed", "oneway", "geometry"
// (WKT LINESTRING, lon lat order, as OSMnx writes it). In a directed graph each edge is one
// direction unless it is oneway=False in an undirected graph; in an undirected graph each
// edge is both directions unless oneway says otherwise. Edges of classes the profile excludes
// are skipped and counted.
// Errors: unreadable file, XML syntax error (with line), nodes without coordinates, an edge naming
// an unknown node, no edges left.
absl::Status ImportGraphMlFile(const std::string& path, const Profile& profile, RoadInput* out);
absl::Status ImportGraphMlText(std::string_view xml, const Profile& profile, RoadInput* out);

}  // namespace evr

#endif  // EVROUTE_ROUTER_IMPORT_GRAPHML_IMPORT_H_
