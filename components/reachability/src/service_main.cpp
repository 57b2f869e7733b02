// afford-reachability: loads reachability maps at start and answers batched queries over DDS
// (service "afford/reachability/query"); lists its maps on "afford/reachability/maps".
#include <afford/core/component.hpp>
#include <afford/core/log.hpp>
#include <afford/core/service.hpp>
#include <afford/msg/eigen_conversions.hpp>
#include <afford/msg/reachability_traits.hpp>
#include <afford/reachability/map_store.hpp>
#include <afford/robot/model.hpp>

namespace {

using afford::msg::ReachabilityQueryReply;
using afford::msg::ReachabilityQueryRequest;
namespace reach = afford::reachability;

class ReachabilityService final : public afford::Component {
 public:
  void configure(afford::ComponentContext& ctx) override {
    auto& p = ctx.params();
    const auto files = p.declare<std::vector<std::string>>(
        "maps", {}, "map files to load (afford reachability generate)",
        {.custom = [](const std::vector<std::string>& v) {
          return v.empty() ? std::string("give at least one map") : std::string();
        }});
    const auto urdf = p.declare<std::string>("robot_urdf", "",
                                             "URDF the maps must have been made for (optional)");
    const auto service =
        p.declare<std::string>("service", "afford/reachability/query", "service name");
    const int threads =
        p.declare<int>("threads", 2, "threads answering queries", {.min = 1, .max = 64});
    std::string robot;
    uint64_t hash = 0;
    if (!urdf.empty()) {
      const auto model = afford::robot::RobotModel::from_urdf_file(urdf);
      robot = model.name();
      hash = model.urdf_hash();
    }
    store_ = std::make_unique<reach::MapStore>(files, robot, hash);
    maps_pub_ = ctx.node().publish<afford::msg::ReachabilityMapInfo>("afford/reachability/maps",
                                                                     afford::Qos::state());
    for (const auto& e : store_->maps()) {
      const auto& h = e.map->header();
      afford::msg::ReachabilityMapInfo info;
      info.end_effector(h.end_effector);
      info.kind(reach::to_string(h.kind));
      info.robot(h.robot_name);
      info.file(e.file);
      info.cell_m(h.grid.cell_m);
      info.orientation_cells(static_cast<uint32_t>(e.map->grid().orientation_cells()));
      info.filled_cells(e.map->filled());
      info.samples(h.samples);
      maps_pub_.publish(info);
      AFFORD_LOG_INFO("loaded {}: {} map of {} ({} cells filled)", e.file, info.kind(),
                      h.end_effector, info.filled_cells());
    }
    server_ =
        std::make_unique<afford::ServiceServer<ReachabilityQueryRequest, ReachabilityQueryReply>>(
            ctx.node(), service, [this](const ReachabilityQueryRequest& r) { return answer(r); },
            afford::ServiceOptions{.threads = threads});
  }

 private:
  ReachabilityQueryReply answer(const ReachabilityQueryRequest& r) const {
    reach::BatchQuery q;
    q.end_effector = r.end_effector();
    q.kind = r.kind();
    q.points_S.reserve(r.points().size());
    for (const auto& p : r.points()) q.points_S.emplace_back(p.x(), p.y(), p.z());
    q.alignment.axis = static_cast<int>(r.axis());
    q.alignment.direction_S =
        Eigen::Vector3d(r.direction().x(), r.direction().y(), r.direction().z());
    q.best_k = static_cast<int>(r.best_k());
    reach::BatchResult res;
    try {
      res = store_->query(q);
    } catch (const std::invalid_argument& e) {
      throw afford::BadRequest(e.what());
    }
    ReachabilityQueryReply rep;
    rep.map_file(res.map_file);
    rep.kind(reach::to_string(res.kind));
    rep.qualities(res.qualities);
    for (const auto& b : res.best) {
      rep.best_poses().push_back(afford::msg::to_msg(b.X_SE));
      rep.best_qualities().push_back(b.quality);
      rep.best_points().push_back(static_cast<uint32_t>(b.point));
    }
    return rep;
  }

  std::unique_ptr<reach::MapStore> store_;
  afford::Publisher<afford::msg::ReachabilityMapInfo> maps_pub_;
  std::unique_ptr<afford::ServiceServer<ReachabilityQueryRequest, ReachabilityQueryReply>> server_;
};

}  // namespace

int main(int argc, char** argv) {
  return afford::run_component(
      argc, argv, "afford-reachability",
      "Serves extended reachability map queries (Eq. 5/6, best poses) over DDS",
      [] { return std::make_unique<ReachabilityService>(); });
}
