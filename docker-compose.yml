# teamstudy in production: PostgreSQL, a one-shot migration, the app with several workers, and
# Caddy in front of it (HTTPS for DOMAIN). Settings come from .env (see .env.example); the steps
# from a fresh server are in docs/deploy.md.
#   cp .env.example .env && $EDITOR .env && docker compose up -d --build
# The same image runs the teamstudy command: docker compose run --rm app teamstudy export --out /exports

# Caddy's fixed address on the front network; the app trusts X-Forwarded-* headers from it alone
# (FORWARDED_ALLOW_IPS below), so no other container or client can claim another address or
# scheme. The subnet lies outside Docker's default pools (172.17-31.x.x, 192.168.x.x) so that it
# does not collide with other compose projects; if your own network uses it, change both.
x-caddy-address: &caddy-address 172.16.238.10
x-front-subnet: &front-subnet 172.16.238.0/24

x-teamstudy: &teamstudy
  build: .
  image: teamstudy:local
  env_file: .env
  environment: &teamstudy-environment
    DATABASE_URL: postgresql+psycopg://teamstudy:${POSTGRES_PASSWORD:?set POSTGRES_PASSWORD in .env}@db:5432/teamstudy
    RESEARCHER_TOKEN: ${RESEARCHER_TOKEN:?set RESEARCHER_TOKEN in .env}
    PSEUDONYM_KEY: ${PSEUDONYM_KEY:?set PSEUDONYM_KEY in .env}
    SIMULATION_KEY: ${SIMULATION_KEY:?set SIMULATION_KEY in .env}
    ALLOW_CONDITION_OVERRIDE: ${ALLOW_CONDITION_OVERRIDE:-false}
  networks: [back]

services:
  db:
    image: postgres:15
    restart: unless-stopped
    environment:
      POSTGRES_USER: teamstudy
      POSTGRES_PASSWORD: ${POSTGRES_PASSWORD:?set POSTGRES_PASSWORD in .env}
      POSTGRES_DB: teamstudy
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U teamstudy -d teamstudy"]
      interval: 5s
      retries: 20
    networks: [back]

  # Runs once per `docker compose up` and exits; the app starts only after it succeeded.
  migrate:
    <<: *teamstudy
    command: ["teamstudy", "migrate"]
    restart: "no"
    depends_on:
      db:
        condition: service_healthy

  # The image's CMD: teamstudy serve --workers 4 --proxy-headers --no-migrate. Not published:
  # only Caddy reaches it. /app/data keeps the solved MDPs; ./exports receives exports.
  app:
    <<: *teamstudy
    environment:
      <<: *teamstudy-environment
      FORWARDED_ALLOW_IPS: *caddy-address
    restart: unless-stopped
    volumes:
      - appdata:/app/data
      - ./exports:/exports
    depends_on:
      db:
        condition: service_healthy
      migrate:
        condition: service_completed_successfully
    networks: [back, front]

  caddy:
    image: caddy:2
    restart: unless-stopped
    ports:
      - "80:80"
      - "443:443"
      - "443:443/udp"
    environment:
      DOMAIN: ${DOMAIN:?set DOMAIN in .env}
    volumes:
      - ./Caddyfile:/etc/caddy/Caddyfile:ro
      - caddy_data:/data
      - caddy_config:/config
    depends_on:
      app:
        condition: service_healthy
    networks:
      front:
        ipv4_address: *caddy-address

networks:
  # The database's network has no way out and no Caddy on it.
  back:
    internal: true
  front:
    ipam:
      config:
        - subnet: *front-subnet

volumes:
  pgdata:
  appdata:
  caddy_data:
  caddy_config:
