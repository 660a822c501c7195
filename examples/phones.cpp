// Labels from aligners and TTS engines to phone ids, and phones to viseme classes.
#include <coart/phone/phone_set.hpp>
#include <coart/phone/viseme_map.hpp>

#include <cstdio>

int main() {
  // [phones]
  const auto& ps = coart::PhoneSet::arpabet();
  const auto& vm = coart::VisemeMap::oculus15();
  for (const char* label : {"sil", "HH", "AH0", "L", "OW1", "pau", "b", "@"}) {
    const coart::PhoneId p = ps.map(label);
    std::printf("%-4s -> %-3s (viseme %s)\n", label, std::string(ps.name(p)).c_str(),
                vm.class_name(vm.of(p)).c_str());
  }
  // [phones]
  return ps.name(ps.map("OW1")) == "OW" && vm.class_name(vm.of(ps.map("b"))) == "PP" ? 0 : 1;
}
