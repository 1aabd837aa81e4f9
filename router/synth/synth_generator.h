#ifndef EVROUTE_ROUTER_SYNTH_SYNTH_GENERATOR_H_
#define EVROUTE_ROUTER_SYNTH_SYNTH_GENERATOR_H_

// The generator behind GenerateSyntheticNetwork, shared by synth.cc (the generated country) and
// synth_real.cc (the Germany-like network grown from real data). Not a public interface.

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "router/synth/synth.h"

namespace evr::synth_detail {

using internal::PlanePoint;

inline double Dist2(PlanePoint a, PlanePoint b) { return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y); }

constexpr double kKmPerDegree = std::numbers::pi * kEarthRadiusM / 180.0 / 1000.0;
constexpr double kPaperNodes = 4318497;
constexpr double kPaperAreaKm2 = 800.0 * 600.0;

// Deterministic on every platform (the standard distributions are not): xoshiro256**, seeded
// by splitmix64.
class Rng {
 public:
  explicit Rng(uint64_t seed) {
    for (uint64_t& s : s_) {
      seed += 0x9e3779b97f4a7c15ULL;
      uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      s = z ^ (z >> 31);
    }
  }
  uint64_t Next() {
    const uint64_t result = Rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0], s_[3] ^= s_[1], s_[1] ^= s_[2], s_[0] ^= s_[3], s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  size_t Index(size_t n) { return static_cast<size_t>(Uniform() * static_cast<double>(n)) % n; }
  bool Chance(double p) { return Uniform() < p; }
  double Normal() {
    const double u = 1.0 - Uniform(), v = Uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2 * std::numbers::pi * v);
  }

 private:
  static uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

// maxspeed tag values a segment can carry (index 0: no tag, the profile's class default).
inline constexpr const char* kMaxspeedTags[] = {"", "50", "60", "70", "80", "100", "120", "DE:rural", "none", "130"};
enum Speed : uint8_t { kNoTag, k50, k60, k70, k80, k100, k120, kRural, kNone, k130 };

struct Place {
  PlanePoint pos;
  double population = 0;
  double radius_km = 0;  // built-up area: 50 km/h inside
  uint32_t vertex = 0;
};

struct Road {
  RoadClass road_class = RoadClass::kSecondary;
  bool oneway = false;
  bool at_grade = true;  // crossings with other at-grade roads become junctions
  std::string ref;
  std::vector<uint32_t> vertices;
  std::vector<uint8_t> speed;  // per segment, an index into kMaxspeedTags
};

struct Station {
  PlanePoint pos;
  double kw = 0;
  uint32_t points = 0;
  std::string name;
};

// A town of the places file.
struct RealPlace {
  LatLon pos;
  double population = 0;
};

// Where motorways meet: a motorway city (generated country) or an ETISplus junction (real mode).
struct Hub {
  PlanePoint pos;
  uint32_t vertex = 0;  // the city feeder's end
};

// Motorway end at a hub: arriving carriageway's last vertex, departing one's first.
struct MotorwayEnd {
  uint32_t arrive = 0;
  uint32_t depart = 0;
  PlanePoint toward;  // unit direction from the city centre
  double radius = 0;
};

class Generator {
 public:
  Generator(const SynthOptions& o, const ProgressCallback& progress) : o_(o), rng_(o.seed), progress_(progress) {}

  absl::StatusOr<SynthSummary> Run(const std::string& path);

 private:
  uint32_t AddVertex(PlanePoint p) {
    vertices_.push_back(p);
    return static_cast<uint32_t>(vertices_.size() - 1);
  }
  // A curved line a -> b: meanders of a few wavelengths, smaller for higher classes.
  std::vector<PlanePoint> Meander(PlanePoint a, PlanePoint b, double amplitude, double step_km, double t0 = 0,
                                  double t1 = 1);
  void AddRoad(Road road) { roads_.push_back(std::move(road)); }
  // A two-way (or one-way pair) road between two vertices along `line` (vertices included).
  void AddLine(const std::vector<PlanePoint>& line, uint32_t from, uint32_t to, RoadClass c, bool oneway, bool at_grade,
               const std::string& ref, double urban_from_km, double urban_to_km, Speed rural, Speed urban);
  Speed RuralSpeed(RoadClass c);
  void PlacePlaces();
  void BuildRoads();
  void AddMotorway(uint32_t a, uint32_t b);
  // Dual carriageways along `centre` between hubs a and b (its ends 0.8 km short of them). An
  // empty `normals` offsets both by the a->b normal, else each point by its own unit normal.
  void AddMotorwayLine(uint32_t a, uint32_t b, std::vector<PlanePoint> centre, const std::vector<PlanePoint>& normals);
  void AddPlaceRoad(uint32_t a, uint32_t b, RoadClass c);
  void AddLink(uint32_t from, uint32_t to, PlanePoint bend, RoadClass c);
  void BuildInterchanges();
  void AddStreetGrids();
  void InsertCrossings();
  void PlaceStations();
  Station DrawStation(PlanePoint pos);
  absl::Status Write(const std::string& path);
  // Real mode (synth_real.cc): real towns, the ETISplus links bent to the OSM motorway nodes.
  absl::Status BuildFromRealData();
  void PlaceRealPlaces(const std::vector<RealPlace>& real_places);
  void JoinHubsToPlaces();
  PlanePoint ToPlane(LatLon p) const {
    return {(p.lon - o_.centre.lon) * kKmPerDegree * std::cos(o_.centre.lat * std::numbers::pi / 180),
            (p.lat - o_.centre.lat) * kKmPerDegree};
  }
  LatLon ToLatLon(PlanePoint p) const {
    const double lat = o_.centre.lat + p.y / kKmPerDegree;
    return {lat, o_.centre.lon + p.x / (kKmPerDegree * std::cos(o_.centre.lat * std::numbers::pi / 180))};
  }

  bool real() const { return !o_.skeleton_path.empty(); }

  SynthOptions o_;  // a copy: the real mode sets the centre and size from the data
  Rng rng_;
  const ProgressCallback& progress_;
  std::vector<Place> places_;
  size_t motorway_cities_ = 0, trunk_places_ = 0, primary_places_ = 0;
  std::vector<PlanePoint> vertices_;
  std::vector<Road> roads_;
  std::vector<Hub> hubs_;                                // the places' first, in the generated country
  std::vector<std::vector<MotorwayEnd>> motorway_ends_;  // per hub
  struct MotorwayLine {
    std::vector<PlanePoint> centre;
    std::vector<uint32_t> forward, backward;  // vertex per centre point, same index
    std::string ref;
  };
  std::vector<MotorwayLine> motorways_;
  std::vector<Station> stations_;
  SynthSummary summary_;
  int ref_counter_[kRoadClassCount] = {};
};

}  // namespace evr::synth_detail

#endif  // EVROUTE_ROUTER_SYNTH_SYNTH_GENERATOR_H_
