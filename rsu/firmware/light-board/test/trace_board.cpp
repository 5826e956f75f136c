// The firmware's board driven by a trace on stdin, for the Rust tests that
// hold it to rsu::rosserial::Board byte for byte. One line in per step:
//   <t_ms> <hex bytes from the host, or ->      or      <t_ms> close
// one line out: each head's lamp (R, Y, G or D), then the hex bytes the
// board sent (or -).
#include <stdio.h>
#include <stdlib.h>

#include "../light_board.h"

using namespace lightboard;

static const char* const GROUPS[] = {"northbound", "eastbound"};

static int hex(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

int main() {
  static Board<2> board(GROUPS, 0);
  static char line[1 << 16];
  const char lamps[] = {'R', 'Y', 'G', 'D'};
  while (fgets(line, sizeof(line), stdin)) {
    char* p = line;
    unsigned long t = strtoul(p, &p, 10);
    while (*p == ' ') ++p;
    uint32_t now = (uint32_t)t;
    if (p[0] == 'c') {
      board.disconnected(now);
    } else {
      for (; hex(p[0]) >= 0 && hex(p[1]) >= 0; p += 2)
        board.receive((uint8_t)(hex(p[0]) * 16 + hex(p[1])), now);
    }
    board.tick(now);
    printf("%c%c ", lamps[board.lamp(0, now)], lamps[board.lamp(1, now)]);
    if (!board.tx_len()) printf("-");
    for (size_t i = 0; i < board.tx_len(); ++i) printf("%02x", board.tx()[i]);
    printf("\n");
    fflush(stdout);
    board.clear_tx();
  }
  return 0;
}
