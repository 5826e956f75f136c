// The light board's logic: rosserial framing, topic negotiation and the
// fail-safe, with no Arduino or network code, so the host's g++ builds and
// tests it (test/host_test.cpp) and the Rust tests hold it to the same
// behaviour as rsu::rosserial::Board (test/trace_board.cpp).
//
// Wire format (ROS wiki, rosserial protocol, Hydro and later):
//   0xff 0xfe len_lo len_hi len_checksum topic_lo topic_hi payload data_checksum
// with len_checksum = 255 - ((len_lo + len_hi) % 256) and
// data_checksum = 255 - ((topic_lo + topic_hi + payload bytes) % 256).
//
// Fail-safe: no valid frame from the host for LINK_TIMEOUT_MS (the RSU
// refreshes every 200 ms), a closed link, or a TX stop: every head forgets
// its state and flashes yellow, on for the first half of each
// FLASH_PERIOD_MS. A head shows red or green again only once the host has
// sent its state on the new link, so it never shows a stale one.
//
// No heap, no exceptions: fixed buffers sized for the ESP8266's 512-byte
// rosserial limit. C++11.
#ifndef LIGHT_BOARD_H
#define LIGHT_BOARD_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

namespace lightboard {

const uint8_t SYNC = 0xff;
const uint8_t VERSION = 0xfe;
const size_t OVERHEAD = 8;
const size_t MAX_PAYLOAD = 512;

const uint16_t ID_PUBLISHER = 0;
const uint16_t ID_SUBSCRIBER = 1;
const uint16_t ID_LOG = 7;
const uint16_t ID_TIME = 10;
const uint16_t ID_TX_STOP = 11;
const uint16_t FIRST_USER = 100;

const uint32_t LINK_TIMEOUT_MS = 600;
const uint32_t FLASH_PERIOD_MS = 1000;
const uint32_t TIME_EVERY_MS = 1000;
const int32_t BUFFER_SIZE = 512;

const char BOOL_TYPE[] = "std_msgs/Bool";
const char BOOL_MD5[] = "8b94c1b53db61fb6aed406028ad6332a";

enum Lamp { RED, YELLOW, GREEN, DARK };

inline uint8_t checksum(const uint8_t* bytes, size_t n, uint8_t start = 0) {
  uint8_t sum = start;
  for (size_t i = 0; i < n; ++i) sum = (uint8_t)(sum + bytes[i]);
  return (uint8_t)(255 - sum);
}

// Appends a frame to out (capacity cap, length *len). False if it does not
// fit or the payload is over MAX_PAYLOAD.
inline bool encode(uint16_t topic, const uint8_t* payload, size_t n,
                   uint8_t* out, size_t cap, size_t* len) {
  if (n > MAX_PAYLOAD || *len + n + OVERHEAD > cap) return false;
  uint8_t* o = out + *len;
  o[0] = SYNC;
  o[1] = VERSION;
  o[2] = (uint8_t)(n & 0xff);
  o[3] = (uint8_t)(n >> 8);
  o[4] = checksum(o + 2, 2);
  o[5] = (uint8_t)(topic & 0xff);
  o[6] = (uint8_t)(topic >> 8);
  if (n) memcpy(o + 7, payload, n);
  o[7 + n] = checksum(o + 5, 2 + n);
  *len += n + OVERHEAD;
  return true;
}

// A byte-at-a-time frame decoder. push() returns true when a frame is
// complete (topic(), payload(), length()); then again() until false takes
// any further frame already buffered (after a resync). A bad checksum or an
// oversized length counts a rejection and the search starts again from the
// byte after the bad sync, so garbage costs only itself.
class Decoder {
 public:
  Decoder() : n_(0), rejected_(0), ready_(false) {}

  void reset() { n_ = 0; ready_ = false; }

  bool push(uint8_t b) {
    consume();
    if (n_ >= sizeof(buf_)) drop_first();  // cannot happen: lengths are checked
    buf_[n_++] = b;
    return scan();
  }

  bool again() {
    consume();
    return scan();
  }

  uint16_t topic() const { return (uint16_t)(buf_[5] | (buf_[6] << 8)); }
  const uint8_t* payload() const { return buf_ + 7; }
  size_t length() const { return (size_t)(buf_[2] | (buf_[3] << 8)); }
  uint32_t rejected() const { return rejected_; }

 private:
  enum Verdict { NEED_MORE, COMPLETE, BAD };

  void consume() {
    if (!ready_) return;
    size_t f = length() + OVERHEAD;
    memmove(buf_, buf_ + f, n_ - f);
    n_ -= f;
    ready_ = false;
  }

  bool scan() {
    for (;;) {
      Verdict v = check();
      if (v == COMPLETE) { ready_ = true; return true; }
      if (v == NEED_MORE) return false;
      ++rejected_;
      drop_first();
    }
  }

  Verdict check() {
    for (;;) {
      size_t skip = 0;
      while (skip < n_ && buf_[skip] != SYNC) ++skip;
      if (skip) { memmove(buf_, buf_ + skip, n_ - skip); n_ -= skip; }
      if (n_ < 2) return NEED_MORE;
      if (buf_[1] == VERSION) break;
      drop_first();  // a lone 0xff is not a frame, and not worth a count
    }
    if (n_ < 5) return NEED_MORE;
    if (buf_[4] != checksum(buf_ + 2, 2)) return BAD;
    size_t len = length();
    if (len > MAX_PAYLOAD) return BAD;
    if (n_ < len + OVERHEAD) return NEED_MORE;
    if (buf_[7 + len] != checksum(buf_ + 5, 2 + len)) return BAD;
    return COMPLETE;
  }

  void drop_first() {
    if (!n_) return;
    memmove(buf_, buf_ + 1, n_ - 1);
    --n_;
  }

  uint8_t buf_[MAX_PAYLOAD + OVERHEAD];
  size_t n_;
  uint32_t rejected_;
  bool ready_;
};

// The board: HEADS heads, each subscribed to /light/<group>/state.
template <size_t HEADS>
class Board {
 public:
  // groups: HEADS names, kept by pointer (string literals in the sketch).
  Board(const char* const* groups, uint32_t now_ms)
      : groups_(groups), linked_(false), negotiated_(false), last_rx_(0),
        lost_at_(now_ms), last_time_request_(now_ms), tx_len_(0) {
    for (size_t i = 0; i < HEADS; ++i) known_[i] = false;
  }

  // The transport closed: fail safe now.
  void disconnected(uint32_t now_ms) {
    decoder_.reset();
    lose(now_ms);
  }

  void receive(uint8_t b, uint32_t now_ms) {
    expire(now_ms);
    for (bool got = decoder_.push(b); got; got = decoder_.again()) handle(now_ms);
  }

  void tick(uint32_t now_ms) {
    expire(now_ms);
    if (negotiated_ && now_ms - last_time_request_ >= TIME_EVERY_MS) {
      send(ID_TIME, 0, 0);
      last_time_request_ = now_ms;
    }
  }

  Lamp lamp(size_t head, uint32_t now_ms) const {
    bool live = linked_ && now_ms - last_rx_ < LINK_TIMEOUT_MS;
    if (live && head < HEADS && known_[head]) return green_[head] ? GREEN : RED;
    return (now_ms - lost_at_) % FLASH_PERIOD_MS < FLASH_PERIOD_MS / 2 ? YELLOW : DARK;
  }

  bool fallback(uint32_t now_ms) const {
    for (size_t i = 0; i < HEADS; ++i)
      if (lamp(i, now_ms) != GREEN && lamp(i, now_ms) != RED) return true;
    return false;
  }

  // Bytes for the host; the sketch writes them and calls clear_tx().
  const uint8_t* tx() const { return tx_; }
  size_t tx_len() const { return tx_len_; }
  void clear_tx() { tx_len_ = 0; }
  uint32_t rejected() const { return decoder_.rejected(); }

 private:
  void handle(uint32_t now_ms) {
    uint16_t t = decoder_.topic();
    if (t == ID_PUBLISHER) {
      alive(now_ms);
      negotiate(now_ms);
    } else if (t == ID_TIME) {
      alive(now_ms);
    } else if (t == ID_TX_STOP) {
      lose(now_ms);
    } else if (t >= FIRST_USER && t < FIRST_USER + HEADS) {
      if (decoder_.length() >= 1) {
        alive(now_ms);
        known_[t - FIRST_USER] = true;
        green_[t - FIRST_USER] = decoder_.payload()[0] != 0;
      }
    }
  }

  void alive(uint32_t now_ms) { linked_ = true; last_rx_ = now_ms; }

  void expire(uint32_t now_ms) {
    if (linked_ && now_ms - last_rx_ >= LINK_TIMEOUT_MS) lose(last_rx_ + LINK_TIMEOUT_MS);
  }

  void lose(uint32_t at_ms) {
    bool any = negotiated_;
    for (size_t i = 0; i < HEADS; ++i) { any = any || known_[i]; known_[i] = false; }
    if (any) lost_at_ = at_ms;
    negotiated_ = false;
    linked_ = false;
  }

  void send(uint16_t topic, const uint8_t* p, size_t n) {
    // A full buffer drops the frame: the host asks again.
    encode(topic, p, n, tx_, sizeof(tx_), &tx_len_);
  }

  static size_t put_string(uint8_t* o, const char* s) {
    uint32_t n = (uint32_t)strlen(s);
    o[0] = (uint8_t)n; o[1] = (uint8_t)(n >> 8); o[2] = (uint8_t)(n >> 16); o[3] = (uint8_t)(n >> 24);
    memcpy(o + 4, s, n);
    return 4 + n;
  }

  void negotiate(uint32_t now_ms) {
    uint8_t info[160];
    char topic[64];
    for (size_t i = 0; i < HEADS; ++i) {
      size_t k = 0;
      uint16_t id = (uint16_t)(FIRST_USER + i);
      info[k++] = (uint8_t)(id & 0xff);
      info[k++] = (uint8_t)(id >> 8);
      topic[0] = 0;
      strncat(topic, "/light/", sizeof(topic) - 1);
      strncat(topic, groups_[i], sizeof(topic) - 1 - strlen(topic));
      strncat(topic, "/state", sizeof(topic) - 1 - strlen(topic));
      k += put_string(info + k, topic);
      k += put_string(info + k, BOOL_TYPE);
      k += put_string(info + k, BOOL_MD5);
      int32_t b = BUFFER_SIZE;
      for (int j = 0; j < 4; ++j) info[k++] = (uint8_t)((uint32_t)b >> (8 * j));
      send(ID_SUBSCRIBER, info, k);
    }
    if (!negotiated_) {
      char line[48] = "light board: ";
      char digits[4] = {(char)('0' + (HEADS % 10)), 0, 0, 0};
      strncat(line, digits, sizeof(line) - 1 - strlen(line));
      strncat(line, " heads, link up", sizeof(line) - 1 - strlen(line));
      uint8_t log[64];
      log[0] = 1;  // info
      size_t n = 1 + put_string(log + 1, line);
      send(ID_LOG, log, n);
    }
    negotiated_ = true;
    send(ID_TIME, 0, 0);
    last_time_request_ = now_ms;
  }

  const char* const* groups_;
  Decoder decoder_;
  bool known_[HEADS];
  bool green_[HEADS];
  bool linked_;
  bool negotiated_;
  uint32_t last_rx_;
  uint32_t lost_at_;
  uint32_t last_time_request_;
  uint8_t tx_[1024];
  size_t tx_len_;
};

}  // namespace lightboard

#endif  // LIGHT_BOARD_H
