// A user's program on coart::precompiled: the TextGrid reader is declared extern here and comes
// compiled from the installed static library.
#include <coart/io/textgrid.hpp>
#include <coart/version.hpp>

#ifndef COART_PRECOMPILED
#error "coart::precompiled must define COART_PRECOMPILED"
#endif
#ifndef COART_ENABLE_ASSERTS
#error "coart::precompiled must pass its assertion setting (COART_ENABLE_ASSERTS) on"
#endif

#include <cstdio>

int main() {
  const char* text = R"(File type = "ooTextFile"
Object class = "TextGrid"

xmin = 0
xmax = 1
tiers? <exists>
size = 1
item []:
    item [1]:
        class = "IntervalTier"
        name = "phones"
        xmin = 0
        xmax = 1
        intervals: size = 2
        intervals [1]:
            xmin = 0
            xmax = 0.4
            text = "M"
        intervals [2]:
            xmin = 0.4
            xmax = 1
            text = "AA1"
)";
  const coart::PhoneSequence p = coart::parse_textgrid(text, "consumer.TextGrid");
  const bool ok = p.phones.size() == 2 && p.phones[1].start == 0.4;
  std::printf("coart %s %s (precompiled)\n", coart::version_string, ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
