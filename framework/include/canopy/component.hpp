// The component API. A component is a class derived from canopy::Component,
// registered under a dotted type name with CANOPY_REGISTER_COMPONENT in a plugin
// library (built with canopy_add_plugin in CMake). Lifecycle, in this order:
//   construct -> configure(ctx) -> start() -> callbacks ... -> stop() -> destroy.
// configure only declares (params, ports, timers) and must be harmless to repeat on
// a fresh instance; start() begins work; stop() returns promptly. The callbacks of
// one instance never run concurrently, so a component needs no locks of its own.
//
//   class Doubler : public canopy::Component {
//    public:
//     void configure(canopy::Context& ctx) override {
//       gain_ = ctx.param("gain", 2.0, "output = gain * input");
//       out_ = ctx.publisher<double>("out");
//       ctx.subscribe<double>("in", [this](const double& x) { out_.publish(gain_ * x); });
//     }
//    private:
//     double gain_ = 2.0;
//     canopy::Publisher<double> out_;
//   };
//   CANOPY_REGISTER_COMPONENT(Doubler, "example.doubler", "Multiplies numbers by a gain");
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "canopy/context.hpp"

namespace canopy {

class Component {
 public:
  virtual ~Component() = default;
  virtual void configure(Context& ctx) = 0;
  virtual void start() {}
  virtual void stop() {}
};

using ComponentFactory = std::function<std::unique_ptr<Component>()>;

namespace detail {

struct ComponentFactoryEntry {
  std::string type_name;
  std::string description;
  ComponentFactory create;
};

// This plugin library's own list of factories. Defined in plugin_entry.cpp, which
// canopy_add_plugin compiles into every plugin (hidden: one list per library).
__attribute__((visibility("hidden"))) std::vector<ComponentFactoryEntry>& plugin_factories();

struct ComponentRegistrar {
  ComponentRegistrar(std::string type_name, std::string description, ComponentFactory create) {
    plugin_factories().push_back({std::move(type_name), std::move(description), std::move(create)});
  }
};

}  // namespace detail
}  // namespace canopy

#define CANOPY_DETAIL_CONCAT_INNER(a, b) a##b
#define CANOPY_DETAIL_CONCAT(a, b) CANOPY_DETAIL_CONCAT_INNER(a, b)

// Registers `Class` (default-constructible, derived from canopy::Component) under
// `type_name` ("family.variant") in this plugin library.
#define CANOPY_REGISTER_COMPONENT(Class, type_name, description)                                          \
  static const ::canopy::detail::ComponentRegistrar CANOPY_DETAIL_CONCAT(canopy_registrar_, __COUNTER__)( \
      type_name, description,                                                                             \
      []() -> std::unique_ptr<::canopy::Component> { return std::make_unique<Class>(); })
