// Copy to config.h (which git ignores) and fill in. Never commit config.h:
// it holds your network's password.
#ifndef LIGHT_BOARD_CONFIG_H
#define LIGHT_BOARD_CONFIG_H

// The Wi-Fi network the RSU is on.
#define WIFI_SSID "NETWORK-NAME"
#define WIFI_PASSWORD "NETWORK-PASSWORD"

// The RSU and the rosserial port it listens on (its --rosserial-tcp).
#define RSU_HOST "RSU-ADDRESS"  // the RSU computer's IP address or host name
#define RSU_PORT 11411

#endif
