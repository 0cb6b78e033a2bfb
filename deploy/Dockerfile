# handeyed in a container (README "Running as a service" → Docker). Build from the repository root:
#   docker build -f deploy/Dockerfile -t handeye .
#   docker run -d --name handeyed -p 8080:8080 -v handeye-data:/var/lib/handeye \
#     -v "$PWD/handeyed.json:/etc/handeye/handeyed.json:ro" handeye
# The image listens on 0.0.0.0:8080 (HANDEYE_LISTEN), so handeyed refuses to start unless the config
# it reads (HANDEYE_CONFIG, /etc/handeye/handeyed.json: mount yours) has "tokens", or `--insecure`
# is appended to `docker run ... handeye` (or -e HANDEYE_INSECURE=true) on a trusted network only.

# ---- build: the same Debian packages and build as a developer's machine (deploy/install-deps.sh).
FROM debian:12 AS build
WORKDIR /src
# The packages first, in a layer of their own: a source change does not reinstall them.
COPY deploy/install-deps.sh deploy/
RUN ./deploy/install-deps.sh
COPY . .
RUN cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release -DHANDEYE_WERROR=ON \
      -DHANDEYE_BUILD_TESTS=OFF -DHANDEYE_BUILD_BENCH=OFF \
 && cmake --build /build -j"$(nproc)" \
 && DESTDIR=/staging cmake --install /build --prefix /usr --strip

# ---- runtime: only the shared libraries handeyed and handeye link (readelf -d NEEDED → dpkg -S;
# their own dependencies, e.g. libssl3, come with them), and curl for HEALTHCHECK.
# tests/dockerfile_lint_test.sh checks this list against the binaries of the build tree.
# Ceres (the solver's refinement step) brings glog, SuiteSparse and ATLAS (libf77blas, liblapack).
FROM debian:12-slim
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      coinor-libclp1 \
      coinor-libcoinutils3v5 \
      libatlas3-base \
      libcholmod3 \
      libcpp-httplib0.11 \
      libcxsparse3 \
      libfmt9 \
      libgoogle-glog0v6 \
      libpq5 \
      libpqxx-6.4 \
      libspdlog1.10 \
      libspqr2 \
      libsqlite3-0 \
      libssl3 \
      zlib1g \
      curl \
 && rm -rf /var/lib/apt/lists/* \
 && groupadd --system --gid 10001 handeye \
 && useradd --system --no-log-init --uid 10001 --gid handeye --home-dir /var/lib/handeye \
      --shell /usr/sbin/nologin handeye \
 && install -d -o handeye -g handeye -m 0750 /var/lib/handeye
COPY --from=build /staging/usr/bin/handeyed /staging/usr/bin/handeye /usr/bin/
COPY --from=build /staging/etc/handeye/ /etc/handeye/
COPY --from=build /staging/usr/share/doc/handeye/ /usr/share/doc/handeye/
# Flags override these, these override the config file (README "Configuration").
ENV HANDEYE_LISTEN=0.0.0.0:8080 \
    HANDEYE_DB=/var/lib/handeye/handeye.db \
    HANDEYE_CONFIG=/etc/handeye/handeyed.json \
    HANDEYE_LOG_FORMAT=json
USER handeye:handeye
WORKDIR /var/lib/handeye
VOLUME /var/lib/handeye
EXPOSE 8080
# /healthz needs no token. With TLS (tls_cert), override: curl -fsSk https://127.0.0.1:8080/healthz
HEALTHCHECK --interval=30s --timeout=5s --start-period=15s --retries=3 \
  CMD ["curl", "-fsS", "-o", "/dev/null", "http://127.0.0.1:8080/healthz"]
# SIGTERM: handeyed finishes in-flight requests and solves, then exits (docker stop -t 60 for long solves).
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/bin/handeyed"]
